#include "vtkSMSegmentQueryVolumeRepresentationProxy.h"

#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPVSession.h"
#include "vtkSMStringVectorProperty.h"
#include "vtkSegmentQueryStatisticsInformation.h"

vtkStandardNewMacro(vtkSMSegmentQueryVolumeRepresentationProxy);

void vtkSMSegmentQueryVolumeRepresentationProxy::UpdatePropertyInformationInternal(
  vtkSMProperty* property)
{
  this->Superclass::UpdatePropertyInformationInternal(property);
  auto* statistics =
    vtkSMStringVectorProperty::SafeDownCast(this->GetProperty("SegmentQueryStatistics"));
  if (!statistics || (property && property != statistics) || !this->ObjectsCreated)
  {
    return;
  }
  vtkNew<vtkSegmentQueryStatisticsInformation> information;
  // The result is not looked at: ParaView 5.11's client session returns false even when the
  // server answered (vtkSMSessionClient::GatherInformation); an empty answer is the failure.
  this->GatherInformation(information, vtkPVSession::RENDER_SERVER);
  if (information->GetStatistics()[0] != '\0')
  {
    statistics->SetElement(0, information->GetStatistics());
  }
}

void vtkSMSegmentQueryVolumeRepresentationProxy::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
}
