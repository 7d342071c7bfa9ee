// The README's "Using it from C++" example, whole: renders MESH's point array ARRAY offscreen
// with segment query and adaptive sampling in the default look and prints the frame statistics.
//   myapp MESH.vtu ARRAY
// Exit 0 when a frame was rendered (the statistics name the segment method and at least one
// query was made), 1 otherwise.
#include "vtkSegmentQueryVolumeMapper.h"

#include <vtkNew.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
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

  vtkNew<vtkSegmentQueryVolumeMapper> mapper;
  mapper->SetInputConnection(reader->GetOutputPort());
  mapper->SetScalarModeToUsePointFieldData();
  mapper->SelectScalarArray(argv[2]);
  mapper->SetTraversalMethodToSegmentQuery();
  mapper->SetSampleDistance(0.0);
  mapper->SetSamplingToAdaptive();
  mapper->GenerateQueryCountImageOn();

  // The default look (README, "The default look"): Inferno over the range, an opacity ramp,
  // a unit distance from the mesh's size and the mean value.
  vtkNew<vtkVolumeProperty> property;
  if (!mapper->ApplyDefaultTransferFunction(property))
  {
    std::cerr << mapper->GetLastErrorMessage() << "\n";
    return 1;
  }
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
