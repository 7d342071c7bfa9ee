// The README's "Using it from C++" example, whole: renders MESH's point array ARRAY offscreen
// with segment query and adaptive sampling and prints the frame statistics.
//   myapp MESH.vtu ARRAY
// Exit 0 when a frame was rendered (the statistics name the segment method and at least one
// query was made), 1 otherwise.
#include "vtkSegmentQueryVolumeMapper.h"

#include <vtkColorTransferFunction.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPiecewiseFunction.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <iostream>
#include <string>

int main(int argc, char** argv)
{
  if (argc != 3)
  {
    std::cerr << "usage: myapp MESH.vtu ARRAY\n";
    return 1;
  }
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName(argv[1]);
  reader->Update();
  double range[2];
  reader->GetOutput()->GetPointData()->GetArray(argv[2])->GetRange(range);

  vtkNew<vtkSegmentQueryVolumeMapper> mapper;
  mapper->SetInputConnection(reader->GetOutputPort());
  mapper->SetScalarModeToUsePointFieldData();
  mapper->SelectScalarArray(argv[2]);
  mapper->SetTraversalMethodToSegmentQuery();
  mapper->SetSampleDistance(0.0);
  mapper->SetSamplingToAdaptive();
  mapper->GenerateQueryCountImageOn();

  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(range[0], 0.23, 0.30, 0.75);
  color->AddRGBPoint(range[1], 0.71, 0.02, 0.15);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(range[0], 0.0);
  opacity->AddPoint(range[1], 1.0);
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);

  vtkNew<vtkRenderer> renderer;
  renderer->AddVolume(volume);
  vtkNew<vtkRenderWindow> renderWindow;
  renderWindow->SetOffScreenRendering(1);
  renderWindow->SetSize(160, 160);
  renderWindow->AddRenderer(renderer);
  renderer->ResetCamera();
  renderWindow->Render();

  const std::string json = mapper->GetLastRenderStatisticsJSON();
  std::cout << json << "\n";
  const bool rendered = mapper->GetLastErrorMessage()[0] == '\0' &&
    json.find("\"segment\"") != std::string::npos && mapper->GetLastQueriesPerRay() > 0.0;
  return rendered ? 0 : 1;
}
