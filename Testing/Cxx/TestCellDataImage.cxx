// Regression image: cell data (can.vtu's EQPS), constant per cell, on deformed hexes of which
// 51 have a negative scaled Jacobian.
#include "RegressionScene.h"

int TestCellDataImage(int argc, char* argv[])
{
  sqtest::RegressionScene scene;
  scene.grid = sqtest::ReadBundledMesh("can.vtu");
  scene.array = "EQPS";
  scene.cellData = true;
  return sqtest::RenderAndCompare(argc, argv, scene);
}
