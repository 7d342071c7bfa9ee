// Regression image: the blunt-fin tetrahedral mesh (187k tets, with zero-volume tets and
// slivers), point data Density.
#include "RegressionScene.h"

int TestTetMeshImage(int argc, char* argv[])
{
  sqtest::RegressionScene scene;
  scene.grid = sqtest::ReadBundledMesh("bluntfin_tet.vtu");
  scene.array = "Density";
  return sqtest::RenderAndCompare(argc, argv, scene);
}
