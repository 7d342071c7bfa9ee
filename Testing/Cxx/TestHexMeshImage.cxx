// Regression image: a hexahedral mesh (hexa.vtk, 10648 hexes), point data, Newton-inverted
// trilinear interpolation in every sample.
#include "RegressionScene.h"

int TestHexMeshImage(int argc, char* argv[])
{
  sqtest::RegressionScene scene;
  scene.grid = sqtest::ReadBundledMesh("hexa.vtk");
  scene.array = "scalars";
  return sqtest::RenderAndCompare(argc, argv, scene);
}
