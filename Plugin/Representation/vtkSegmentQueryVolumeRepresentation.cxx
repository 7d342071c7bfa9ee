#include "vtkSegmentQueryVolumeRepresentation.h"

#include "vtkAlgorithm.h"
#include "vtkAlgorithmOutput.h"
#include "vtkColorTransferFunction.h"
#include "vtkCommand.h"
#include "vtkCompositeDataSet.h"
#include "vtkExtractBlockUsingDataAssembly.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMath.h"
#include "vtkMergeBlocks.h"
#include "vtkObjectFactory.h"
#include "vtkPVRenderView.h"
#include "vtkSegmentQueryVolumeMapper.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"
#include "vtkMatrix4x4.h"
#include "vtkPVGeometryFilter.h"
#include "vtkPVLODVolume.h"
#include "vtkPolyDataMapper.h"

namespace
{
const char* MapperName = "Segment Query";
}

vtkStandardNewMacro(vtkSegmentQueryVolumeRepresentation);

vtkSegmentQueryVolumeRepresentation::vtkSegmentQueryVolumeRepresentation()
  : Mapper(vtkSegmentQueryVolumeMapper::New())
  , Grid(vtkSmartPointer<vtkUnstructuredGrid>::New())
{
  this->AddVolumeMapper(MapperName, this->Mapper);
  this->Superclass::SetActiveVolumeMapper(MapperName);
  this->Mapper->AddObserver(
    vtkCommand::ProgressEvent, this, &vtkSegmentQueryVolumeRepresentation::ForwardBuildProgress);
  // The Volume representation's preprocessor (which tetrahedralizes) never runs: RequestData
  // and ProcessViewRequest replace the parts of that class that use it.
}

vtkSegmentQueryVolumeRepresentation::~vtkSegmentQueryVolumeRepresentation()
{
  this->Mapper->Delete();
}

void vtkSegmentQueryVolumeRepresentation::SetActiveVolumeMapper(const char*)
{
  this->Superclass::SetActiveVolumeMapper(MapperName);
}

// ParaView registers each proxy's VTK object with its progress handler (vtkPVProgressHandler),
// which reads the progress text of the object that reports: ours, during the event.
void vtkSegmentQueryVolumeRepresentation::ForwardBuildProgress(vtkObject*, unsigned long, void* fraction)
{
  const char* text = this->Mapper->GetProgressText();
  if (!text)
  {
    return; // the pipeline pass of the mapper itself, not a build
  }
  const double done = *static_cast<double*>(fraction);
  if (done == 0.0)
  {
    this->SetAbortExecute(0); // a build starts: cleared as VTK's executives clear it
  }
  this->SetProgressText(text);
  this->UpdateProgress(done);
  this->SetProgressText(nullptr);
  if (this->GetAbortExecute())
  {
    this->Mapper->SetAbortExecute(1); // seen by the build as soon as this event returns
  }
}

vtkSegmentQueryVolumeMapper* vtkSegmentQueryVolumeRepresentation::GetSegmentQueryMapper()
{
  return this->Mapper;
}

vtkSmartPointer<vtkUnstructuredGrid> vtkSegmentQueryVolumeRepresentation::PrepareGrid(
  vtkDataObject* input)
{
  vtkSmartPointer<vtkDataObject> data = input;
  if (auto composite = vtkCompositeDataSet::SafeDownCast(input))
  {
    // The selected blocks as one dataset, as ParaView's Volume representation does (each
    // block keeps its own points: MergePointsOff).
    this->BlockExtractor->SetInputData(composite);
    this->BlockExtractor->Update();
    this->BlockExtractor->SetInputData(nullptr);
    vtkNew<vtkMergeBlocks> merger;
    merger->SetInputData(this->BlockExtractor->GetOutputDataObject(0));
    merger->MergePointsOff();
    merger->Update();
    data = merger->GetOutputDataObject(0);
  }
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  if (auto unstructured = vtkUnstructuredGrid::SafeDownCast(data))
  {
    grid->ShallowCopy(unstructured); // the grid's own arrays: no copy, no tetrahedralization
  }
  else if (vtkUnstructuredGridBase::SafeDownCast(data))
  {
    grid->DeepCopy(data); // another implementation of the unstructured grid API
  }
  else
  {
    vtkErrorMacro("Segment Query Volume renders unstructured grids; the input is a "
      << (data ? data->GetClassName() : "null object"));
    return nullptr;
  }
  grid->RemoveGhostCells(); // a no-op without ghost cells; in MPI each rank keeps its own cells
  return grid;
}

int vtkSegmentQueryVolumeRepresentation::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkMath::UninitializeBounds(this->DataBounds);
  this->Grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  if (inputVector[0]->GetNumberOfInformationObjects() == 1)
  {
    vtkAlgorithmOutput* port = this->GetInternalOutputPort();
    port->GetProducer()->Update(port->GetIndex());
    vtkSmartPointer<vtkUnstructuredGrid> grid =
      this->PrepareGrid(port->GetProducer()->GetOutputDataObject(port->GetIndex()));
    if (!grid)
    {
      return 0;
    }
    this->Grid = grid;
    if (this->Grid->GetNumberOfCells() > 0)
    {
      this->Grid->GetBounds(this->DataBounds);
    }
    if (this->UseSeparateOpacityArray)
    {
      this->AppendOpacityComponent(this->Grid);
    }
  }
  // The Volume representation's own data stage (its tetrahedralizing preprocessor) is skipped.
  return this->vtkVolumeRepresentation::RequestData(request, inputVector, outputVector);
}

// vtkVolumeRepresentation's part of the view passes (visibility, the data update), then this
// class's in place of vtkUnstructuredGridVolumeRepresentation's, which would hand the view its
// tetrahedralizing preprocessor's output: the same delivery, redistribution, ordered
// compositing, bounds and level of detail, with the grid's own cells.
int vtkSegmentQueryVolumeRepresentation::ProcessViewRequest(
  vtkInformationRequestKey* requestType, vtkInformation* inInfo, vtkInformation* outInfo)
{
  if (!this->vtkVolumeRepresentation::ProcessViewRequest(requestType, inInfo, outInfo))
  {
    return 0;
  }
  if (requestType == vtkPVView::REQUEST_UPDATE())
  {
    outInfo->Set(vtkPVRenderView::NEED_ORDERED_COMPOSITING(), 1);
    vtkPVRenderView::SetPiece(inInfo, this, this->Grid);
    // With data partitions the data stays where it is and the others follow its bounds; else
    // the view may move it and balances the ranks by it.
    vtkPVRenderView::SetOrderedCompositingConfiguration(inInfo, this,
      this->UseDataPartitions ? vtkPVRenderView::USE_BOUNDS_FOR_REDISTRIBUTION
                              : vtkPVRenderView::DATA_IS_REDISTRIBUTABLE |
          vtkPVRenderView::USE_DATA_FOR_LOAD_BALANCING);
    vtkPVRenderView::SetRedistributionModeToUniquelyAssignBoundaryCells(inInfo, this);
    vtkPVRenderView::SetRequiresDistributedRendering(inInfo, this, true);
    vtkNew<vtkMatrix4x4> matrix;
    this->Actor->GetMatrix(matrix);
    vtkPVRenderView::SetGeometryBounds(inInfo, this, this->DataBounds, matrix);
    this->Actor->SetMapper(nullptr);
  }
  else if (requestType == vtkPVView::REQUEST_UPDATE_LOD())
  {
    this->LODGeometryFilter->SetInputData(vtkPVView::GetPiece(inInfo, this));
    this->LODGeometryFilter->SetUseOutline(inInfo->Has(vtkPVRenderView::USE_OUTLINE_FOR_LOD()) ? 1 : 0);
    this->LODGeometryFilter->Update();
    vtkPVRenderView::SetPieceLOD(inInfo, this, this->LODGeometryFilter->GetOutputDataObject(0));
  }
  else if (requestType == vtkPVView::REQUEST_RENDER())
  {
    this->Mapper->SetInputConnection(vtkPVRenderView::GetPieceProducer(inInfo, this));
    this->LODMapper->SetInputConnection(vtkPVRenderView::GetPieceProducerLOD(inInfo, this));
    this->UpdateMapperParameters(); // also gives the actor its mapper
    this->Actor->SetEnableLOD(inInfo->Has(vtkPVRenderView::USE_LOD()) ? 1 : 0);
  }
  return 1;
}

void vtkSegmentQueryVolumeRepresentation::UpdateMapperParameters()
{
  this->Superclass::UpdateMapperParameters();
  // The color map's component choice (Magnitude, X, Y, Z), which the Volume representation
  // passes only to VTK's smart and multi-block mappers.
  if (this->Property && this->Property->GetIndependentComponents())
  {
    vtkColorTransferFunction* colors = this->Property->GetRGBTransferFunction(0);
    this->Mapper->SetVectorMode(colors->GetVectorMode() == vtkScalarsToColors::MAGNITUDE
        ? vtkSegmentQueryVolumeMapper::MAGNITUDE
        : vtkSegmentQueryVolumeMapper::COMPONENT);
    this->Mapper->SetVectorComponent(colors->GetVectorComponent());
  }
}

void vtkSegmentQueryVolumeRepresentation::SetActiveAssembly(const char* name)
{
  this->BlockExtractor->SetAssemblyName(name);
  this->MarkModified();
}

void vtkSegmentQueryVolumeRepresentation::AddBlockSelector(const char* selector)
{
  if (this->BlockExtractor->AddSelector(selector))
  {
    this->MarkModified();
  }
}

void vtkSegmentQueryVolumeRepresentation::RemoveAllBlockSelectors()
{
  this->BlockExtractor->ClearSelectors();
  this->MarkModified();
}

const char* vtkSegmentQueryVolumeRepresentation::GetSegmentQueryStatistics()
{
  this->Statistics = this->Mapper->GetLastRenderStatisticsJSON();
  return this->Statistics.c_str();
}

// Each setter changes the mapper only: the next frame renders with it (the mapper's MTime
// changed), while the data stage (block merging, ghost removal, delivery) is not redone.
#define SQ_FORWARD(Name, Type)                                                                     \
  void vtkSegmentQueryVolumeRepresentation::Set##Name(Type value)                                \
  {                                                                                                \
    this->Mapper->Set##Name(value);                                                                \
  }
SQ_FORWARD(TraversalMethod, int)
SQ_FORWARD(Backend, int)
SQ_FORWARD(VulkanDevice, const char*)
SQ_FORWARD(SampleDistance, double)
SQ_FORWARD(AutomaticSampleDistanceFactor, double)
SQ_FORWARD(Sampling, int)
SQ_FORWARD(Integration, int)
SQ_FORWARD(UseJittering, int)
SQ_FORWARD(EarlyRayTerminationOpacity, double)
SQ_FORWARD(GenerateQueryCountImage, int)
SQ_FORWARD(NumberOfThreads, int)
#undef SQ_FORWARD

void vtkSegmentQueryVolumeRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Grid cells: " << (this->Grid ? this->Grid->GetNumberOfCells() : 0) << "\n";
  os << indent << "Mapper:\n";
  this->Mapper->PrintSelf(os, indent.GetNextIndent());
}
