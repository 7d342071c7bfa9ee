#include "vtkSegmentQueryStatisticsInformation.h"

#include "vtkClientServerStream.h"
#include "vtkObjectFactory.h"
#include "vtkSegmentQueryVolumeRepresentation.h"

vtkStandardNewMacro(vtkSegmentQueryStatisticsInformation);

vtkSegmentQueryStatisticsInformation::vtkSegmentQueryStatisticsInformation()
{
  this->RootOnly = 1;
}

void vtkSegmentQueryStatisticsInformation::CopyFromObject(vtkObject* object)
{
  auto* representation = vtkSegmentQueryVolumeRepresentation::SafeDownCast(object);
  this->Statistics = representation ? representation->GetSegmentQueryStatistics() : "";
}

void vtkSegmentQueryStatisticsInformation::CopyToStream(vtkClientServerStream* stream)
{
  stream->Reset();
  *stream << vtkClientServerStream::Reply << this->Statistics.c_str() << vtkClientServerStream::End;
}

void vtkSegmentQueryStatisticsInformation::CopyFromStream(const vtkClientServerStream* stream)
{
  const char* text = nullptr;
  this->Statistics = stream->GetArgument(0, 0, &text) && text ? text : "";
}

void vtkSegmentQueryStatisticsInformation::AddInformation(vtkPVInformation* other)
{
  auto* statistics = vtkSegmentQueryStatisticsInformation::SafeDownCast(other);
  if (statistics && this->Statistics.empty())
  {
    this->Statistics = statistics->Statistics;
  }
}

void vtkSegmentQueryStatisticsInformation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Statistics: " << this->Statistics << "\n";
}
