// Regression image: an opaque sphere half inside the blunt-fin volume. The volume in front of
// the sphere blends over it; behind it, the volume is cut at the sphere's depth.
#include "RegressionScene.h"

#include "vtkActor.h"
#include "vtkNew.h"
#include "vtkPolyDataMapper.h"
#include "vtkProperty.h"
#include "vtkSphereSource.h"
#include "vtkUnstructuredGrid.h"

int TestIntermixedGeometryImage(int argc, char* argv[])
{
  sqtest::RegressionScene scene;
  scene.grid = sqtest::ReadBundledMesh("bluntfin_tet.vtu");
  scene.array = "Density";
  if (!scene.grid)
    return 1;
  double b[6];
  scene.grid->GetBounds(b);
  vtkNew<vtkSphereSource> sphere;
  sphere->SetCenter(0.5 * (b[0] + b[1]), b[2], 0.5 * (b[4] + b[5]));
  sphere->SetRadius(0.3 * (b[3] - b[2]));
  sphere->SetThetaResolution(48);
  sphere->SetPhiResolution(24);
  vtkNew<vtkPolyDataMapper> sphereMapper;
  sphereMapper->SetInputConnection(sphere->GetOutputPort());
  vtkNew<vtkActor> actor;
  actor->SetMapper(sphereMapper);
  actor->GetProperty()->SetColor(0.9, 0.8, 0.2);
  scene.opaqueProp = actor;
  return sqtest::RenderAndCompare(argc, argv, scene);
}
