// Regression image: gradient shading (vtkVolumeProperty Shade on, its default ambient 0.1,
// diffuse 0.7, specular 0.2, specular power 10) on a hexahedral mesh with point data, whose
// gradients come through the trilinear map's Jacobian.
#include "RegressionScene.h"

int TestShadedImage(int argc, char* argv[])
{
  sqtest::RegressionScene scene;
  scene.grid = sqtest::ReadBundledMesh("hexa.vtk");
  scene.array = "scalars";
  scene.shade = true;
  return sqtest::RenderAndCompare(argc, argv, scene);
}
