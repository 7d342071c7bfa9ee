// Regression image: a genus-1 tetrahedral mesh (a_grid.vtk, volume / convex hull 0.58), so rays
// leave the mesh and re-enter it; the mesh has no data, so the field is the distance to the
// centre, as sq-render renders it.
#include "RegressionScene.h"
#include "SceneSetup.h"

#include "vtkUnstructuredGrid.h"

int TestNonConvexMeshImage(int argc, char* argv[])
{
  sqtest::RegressionScene scene;
  scene.grid = sqtest::ReadBundledMesh("a_grid.vtk");
  if (scene.grid)
    sqapp::AddDistanceToCenterArray(scene.grid);
  scene.array = "DistanceToCenter";
  scene.elevation = 50.0; // looks through the hole
  return sqtest::RenderAndCompare(argc, argv, scene);
}
