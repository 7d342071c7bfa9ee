// Regression image: a conforming mesh of hexes, wedges, pyramids and tets (every native cell
// type in one grid) with the point field x + 2y + z, linear so every cell type reproduces it.
#include "RegressionScene.h"
#include "TestMeshes.h"
#include "VtkTestScenes.h"

int TestMixedMeshImage(int argc, char* argv[])
{
  sqtest::RegressionScene scene;
  scene.grid = sqtest::toVtkGrid(
    sqtest::mixedCells(4), [](const glm::dvec3& p) { return p.x + 2.0 * p.y + p.z; });
  scene.array = "field";
  return sqtest::RenderAndCompare(argc, argv, scene);
}
