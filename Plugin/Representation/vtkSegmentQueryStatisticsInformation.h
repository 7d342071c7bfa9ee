// The statistics of the representation's last frame, fetched from where the volume is rendered:
// ParaView creates this on the render server's root, fills it from the representation there
// (CopyFromObject) and sends it to the client (vtkSMSegmentQueryVolumeRepresentationProxy uses
// it for the information property SegmentQueryStatistics).
#ifndef vtkSegmentQueryStatisticsInformation_h
#define vtkSegmentQueryStatisticsInformation_h

#include "sqSegmentQueryRepresentationModule.h" // for the export macro
#include "vtkPVInformation.h"

#include <string> // for the statistics

class SQSEGMENTQUERYREPRESENTATION_EXPORT vtkSegmentQueryStatisticsInformation
  : public vtkPVInformation
{
public:
  static vtkSegmentQueryStatisticsInformation* New();
  vtkTypeMacro(vtkSegmentQueryStatisticsInformation, vtkPVInformation);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// From a vtkSegmentQueryVolumeRepresentation; empty for anything else.
  void CopyFromObject(vtkObject* object) override;
  void CopyToStream(vtkClientServerStream* stream) override;
  void CopyFromStream(const vtkClientServerStream* stream) override;
  /// Not called: the information is taken from the root process only (rank 0's figures, as in
  /// pvbatch with MPI), see the constructor.
  void AddInformation(vtkPVInformation* other) override;

  /// The statistics JSON (vtkSegmentQueryVolumeRepresentation::GetSegmentQueryStatistics).
  const char* GetStatistics() const { return this->Statistics.c_str(); }

protected:
  vtkSegmentQueryStatisticsInformation();
  ~vtkSegmentQueryStatisticsInformation() override = default;

private:
  vtkSegmentQueryStatisticsInformation(const vtkSegmentQueryStatisticsInformation&) = delete;
  void operator=(const vtkSegmentQueryStatisticsInformation&) = delete;

  std::string Statistics;
};

#endif
