#include "vtkSegmentQueryVolumeRepresentation.h"

#include "vtkObjectFactory.h"
#include "vtkSegmentQueryVolumeMapper.h"

namespace
{
const char* MapperName = "Segment Query";
}

vtkStandardNewMacro(vtkSegmentQueryVolumeRepresentation);

vtkSegmentQueryVolumeRepresentation::vtkSegmentQueryVolumeRepresentation()
  : Mapper(vtkSegmentQueryVolumeMapper::New())
{
  this->AddVolumeMapper(MapperName, this->Mapper);
  this->Superclass::SetActiveVolumeMapper(MapperName);
}

vtkSegmentQueryVolumeRepresentation::~vtkSegmentQueryVolumeRepresentation()
{
  this->Mapper->Delete();
}

void vtkSegmentQueryVolumeRepresentation::SetActiveVolumeMapper(const char*)
{
  this->Superclass::SetActiveVolumeMapper(MapperName);
}

vtkSegmentQueryVolumeMapper* vtkSegmentQueryVolumeRepresentation::GetSegmentQueryMapper()
{
  return this->Mapper;
}

// Each setter changes the mapper and marks the representation modified, so the view renders
// again.
#define SQ_FORWARD(Name, Type)                                                                     \
  void vtkSegmentQueryVolumeRepresentation::Set##Name(Type value)                                \
  {                                                                                                \
    this->Mapper->Set##Name(value);                                                                \
    this->Modified();                                                                              \
  }
SQ_FORWARD(TraversalMethod, int)
SQ_FORWARD(Backend, int)
SQ_FORWARD(VulkanDevice, const char*)
SQ_FORWARD(SampleDistance, double)
SQ_FORWARD(AutomaticSampleDistanceFactor, double)
SQ_FORWARD(Sampling, int)
SQ_FORWARD(Integration, int)
SQ_FORWARD(EarlyRayTerminationOpacity, double)
SQ_FORWARD(GenerateQueryCountImage, int)
SQ_FORWARD(NumberOfThreads, int)
#undef SQ_FORWARD

void vtkSegmentQueryVolumeRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Mapper:\n";
  this->Mapper->PrintSelf(os, indent.GetNextIndent());
}
