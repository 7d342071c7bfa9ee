// The server-manager proxy of "Segment Query Volume" (the XML element
// SegmentQueryVolumeRepresentationProxy in Plugin/SegmentQueryVolume.xml). ParaView reads
// information properties from the client's object, which in client-server does not render
// volumes; this proxy fills SegmentQueryStatistics from the render server's root instead
// (vtkSegmentQueryStatisticsInformation), the same call in every mode: in-process it is the
// local object, with MPI rank 0's.
#ifndef vtkSMSegmentQueryVolumeRepresentationProxy_h
#define vtkSMSegmentQueryVolumeRepresentationProxy_h

#include "sqSegmentQueryRepresentationModule.h" // for the export macro
#include "vtkSMRepresentationProxy.h"

class SQSEGMENTQUERYREPRESENTATION_EXPORT vtkSMSegmentQueryVolumeRepresentationProxy
  : public vtkSMRepresentationProxy
{
public:
  static vtkSMSegmentQueryVolumeRepresentationProxy* New();
  vtkTypeMacro(vtkSMSegmentQueryVolumeRepresentationProxy, vtkSMRepresentationProxy);
  void PrintSelf(ostream& os, vtkIndent indent) override;

protected:
  vtkSMSegmentQueryVolumeRepresentationProxy() = default;
  ~vtkSMSegmentQueryVolumeRepresentationProxy() override = default;

  void UpdatePropertyInformationInternal(vtkSMProperty* property = nullptr) override;

private:
  vtkSMSegmentQueryVolumeRepresentationProxy(const vtkSMSegmentQueryVolumeRepresentationProxy&) = delete;
  void operator=(const vtkSMSegmentQueryVolumeRepresentationProxy&) = delete;
};

#endif
