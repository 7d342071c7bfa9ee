// Hard cases from real data (Testing/HARD_CASES.md): the bundled meshes with their own defects
// go through the generated cases' checks on both backends; and a mesh translated by 1e6 or
// scaled by 1e-6 or 1e6 renders the same image through the VTK pipeline with sq-render's
// defaults (step and unit distance relative to the mesh's size, camera reset to the bounds).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "HardCaseCheck.h"
#include "MeshGeometry.h"
#include "SceneSetup.h"
#include "VtkTestScenes.h"
#include "vtkSegmentQueryConversion.h"
#include "vtkSegmentQueryVolumeMapper.h"

#include "vtkDataSetTriangleFilter.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkShrinkFilter.h"
#include "vtkTransform.h"
#include "vtkTransformFilter.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

namespace
{

// A bundled mesh as a hard case: its array, seen from an oblique direction, sampled at
// sq-render's default step (half the mean cell size).
sqtest::HardCase dataCase(const std::string& file, const std::string& array)
{
  sqtest::HardCase c;
  c.name = file;
  vtkSmartPointer<vtkUnstructuredGrid> grid = sqtest::readData(file);
  std::string error;
  EXPECT_TRUE(vtkSegmentQueryConversion::ConvertForCore(grid, array, false, c.mesh, c.field, error)) << error;
  c.camera = sqtest::orbitCamera(c.mesh, glm::dvec3(1.2, -2.1, 1.4), 40);
  c.step = 0.5 * sq::MeshGeometry::build(sq::Mesh(c.mesh))->meanCellSize;
  return c;
}

class DataHardCase : public ::testing::TestWithParam<sq::BackendKind>
{
};

// 77 zero-volume tetrahedra, 7487 with a dihedral angle under 1 degree, 39 duplicated points.
TEST_P(DataHardCase, BluntFinSliversAndZeroVolumeTetrahedra)
{
  sqtest::checkHardCase(dataCase("bluntfin_tet.vtu", "Density"), GetParam());
}

// 88 duplicated points, 157 open or non-manifold boundary edges: cracks.
TEST_P(DataHardCase, PostCracks)
{
  sqtest::checkHardCase(dataCase("post.vtk", "Pressure"), GetParam());
}

// 2 inverted tetrahedra.
TEST_P(DataHardCase, CombInvertedTetrahedra)
{
  sqtest::checkHardCase(dataCase("comb_tet.vtu", "Density"), GetParam());
}

// Deformed hexahedra with warped faces, 51 with a negative scaled Jacobian (folded): the
// reference's hexahedron is the trilinear map's image (Newton's inverse), the backends' is
// bounded by the face triangles, and in a folded or strongly warped cell the two disagree about
// whole samples. A pixel may differ by the opacity of two samples at the most opaque end of the
// transfer function, 1 - exp(-step / unitDistance) each (measured: one sample, HARD_CASES.md).
TEST_P(DataHardCase, CanFoldedHexahedra)
{
  sqtest::HardCase c = dataCase("can.vtu", "DISPL");
  const double unitDistance = c.mesh.diagonal() / 8.0; // HardCaseCheck's transfer function
  c.referenceTolerance = 2.0 * (1.0 - std::exp(-c.step / unitDistance));
  std::cout << "| can.vtu tolerance | " << c.referenceTolerance << " |\n";
  sqtest::checkHardCase(c, GetParam());
}

// A 4 x 4 x 4 block of voxels split into tetrahedra by VTK's vtkDataSetTriangleFilter, with a
// linear point field; with `cracked`, every cell then given its own copies of its points
// (vtkShrinkFilter with factor 1: each face coincident with its neighbour's, no two cells
// connected), as a writer that does not merge points leaves a mesh.
vtkSmartPointer<vtkUnstructuredGrid> blockOfVoxelTetrahedra(bool cracked)
{
  vtkNew<vtkImageData> voxels;
  voxels->SetDimensions(5, 5, 5);
  vtkNew<vtkDataSetTriangleFilter> tetrahedra;
  tetrahedra->SetInputData(voxels);
  vtkNew<vtkShrinkFilter> shrink;
  shrink->SetShrinkFactor(1.0);
  shrink->SetInputConnection(tetrahedra->GetOutputPort());
  vtkAlgorithm* last = cracked ? static_cast<vtkAlgorithm*>(shrink) : tetrahedra;
  last->Update();
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->DeepCopy(vtkUnstructuredGrid::SafeDownCast(last->GetOutputDataObject(0)));
  vtkNew<vtkFloatArray> field;
  field->SetName("f");
  for (vtkIdType i = 0; i < grid->GetNumberOfPoints(); ++i)
  {
    double x[3];
    grid->GetPoint(i, x);
    field->InsertNextValue(static_cast<float>(x[0] + 2.0 * x[1] + 3.0 * x[2]));
  }
  grid->GetPointData()->SetScalars(field);
  return grid;
}

// That block cracked between all its cells, seen straight down a grid axis from VTK's default
// view direction (sq-render --azimuth 0 --elevation 0), 65 x 65 pixels: the middle column's rays
// run in the grid plane x = 2, along the edges where the tetrahedra's diagonal faces meet it. A
// query from there hit such a face at its edge, of a cell the ray only touches further on; with
// no neighbours to step back to, the query asked again turned about the x axis, stayed in the
// plane, and the samples up to that face were taken as outside the mesh (Embree: 18,094 of
// 18,217 samples at sq-render's default size, lavapipe's query answered otherwise). The cracked
// block must take every sample the merged one takes, and give its image.
TEST_P(DataHardCase, CracksBetweenAllCellsSeenDownAGridAxis)
{
  sqtest::HardCase c;
  c.name = "cracks_down_a_grid_axis";
  std::string error;
  ASSERT_TRUE(vtkSegmentQueryConversion::ConvertForCore(blockOfVoxelTetrahedra(true), "f", false, c.mesh, c.field, error))
    << error;
  sq::Mesh merged;
  sq::ScalarField mergedField;
  ASSERT_TRUE(vtkSegmentQueryConversion::ConvertForCore(blockOfVoxelTetrahedra(false), "f", false, merged, mergedField,
    error)) << error;
  ASSERT_EQ(c.mesh.cellCount(), merged.cellCount());
  ASSERT_GT(c.mesh.pointCount(), 4 * merged.pointCount()); // no point shared
  c.camera = sqtest::orbitCamera(c.mesh, glm::dvec3(0, 0, 1), 65); // the middle column in x = 2
  c.step = 0.5 * sq::MeshGeometry::build(sq::Mesh(c.mesh))->meanCellSize; // sq-render's default
  c.clean = merged;
  c.cleanField = mergedField;
  c.cleanCamera = c.camera;
  c.cleanStep = c.step;
  sqtest::checkHardCase(c, GetParam());
  // Every sample, by every method: the counts the merged block makes.
  for (sq::TraversalMethod method :
    { sq::TraversalMethod::Segment, sq::TraversalMethod::Point, sq::TraversalMethod::Hybrid })
  {
    std::uint64_t samples[2] = { 0, 0 };
    int i = 0;
    for (const sq::Mesh* mesh : { &c.mesh, &merged })
    {
      std::unique_ptr<sq::Backend> backend = sq::createBackend(GetParam());
      backend->setGeometry(sq::MeshGeometry::build(sq::Mesh(*mesh)));
      backend->setScalars(std::make_shared<sq::ScalarField>(i == 0 ? c.field : mergedField));
      backend->setTransferFunction(sq::TransferFunction::ramp(mergedField.rangeMin, mergedField.rangeMax,
        glm::vec3(0.0f), glm::vec3(1.0f), 0.0f, 1.0f));
      sq::RenderRequest request;
      request.camera = c.camera.build();
      request.step = c.step;
      request.method = method;
      samples[i++] = backend->render(request).stats.samplesTotal;
    }
    EXPECT_GT(samples[1], 0u);
    EXPECT_EQ(samples[0], samples[1]) << sq::traversalMethodName(method);
  }
}

INSTANTIATE_TEST_SUITE_P(Data, DataHardCase, ::testing::ValuesIn(sqtest::backendsOfThisBuild()),
  [](const ::testing::TestParamInfo<sq::BackendKind>& info) { return std::string(sq::backendKindName(info.param)); });

// The same mesh translated by 1e6 and scaled by 1e-6 and 1e6 (double-precision points), through
// the mapper with sq-render's defaults: the images agree to 8-bit rounding. (Translation is
// removed by the local frame; scale by the relative step and unit distance.)
TEST(DataHardCase, TranslatedAndScaledMeshesRenderTheSameWithTheDefaults)
{
  vtkSmartPointer<vtkUnstructuredGrid> original = sqtest::readData("Tetrahedron.vtu");
  ASSERT_TRUE(original);
  struct Variant
  {
    const char* what;
    double scale;
    double translation;
  };
  std::vector<unsigned char> reference;
  // One window for all variants: VTK 9.1's X window code aborts now and then when windows are
  // created in quick succession under Xvfb.
  sqtest::VolumeScene scene;
  vtkNew<vtkSegmentQueryVolumeMapper> mapper;
  bool first = true;
  for (const Variant& v : { Variant{ "original", 1.0, 0.0 }, Variant{ "translated by 1e6", 1.0, 1e6 },
         Variant{ "scaled by 1e-6", 1e-6, 0.0 }, Variant{ "scaled by 1e6", 1e6, 0.0 } })
  {
    vtkNew<vtkTransform> transform;
    transform->Translate(v.translation, -2.0 * v.translation, 0.5 * v.translation);
    transform->Scale(v.scale, v.scale, v.scale);
    vtkNew<vtkTransformFilter> filter;
    filter->SetInputData(original);
    filter->SetTransform(transform);
    filter->SetOutputPointsPrecision(vtkAlgorithm::DOUBLE_PRECISION); // float would round 1e6 + x
    filter->Update();
    auto grid = vtkSmartPointer<vtkUnstructuredGrid>(vtkUnstructuredGrid::SafeDownCast(filter->GetOutput()));
    ASSERT_TRUE(grid);
    std::string array, association, error;
    ASSERT_TRUE(sqapp::ChooseScalars(grid, array, association, error)) << error;
    double range[2];
    sqapp::ScalarRange(grid, array, association, range);
    mapper->SetInputData(grid);
    mapper->SelectScalarArray(array.c_str());
    mapper->SetScalarModeToUsePointFieldData();
    if (first)
    {
      scene.setUp(mapper, range, sqapp::DefaultUnitDistance(grid), 64, 64, 30.0, 20.0);
      first = false;
    }
    else
    {
      // sq-render's defaults for this mesh: its own property, the camera reset to its bounds.
      scene.volume->SetProperty(sqapp::DefaultProperty(range, 1.0, sqapp::DefaultUnitDistance(grid)));
      scene.renderer->ResetCamera(grid->GetBounds()); // keeps the view direction
      scene.renderer->ResetCameraClippingRange();
    }
    const std::vector<unsigned char> pixels = scene.renderPixels();
    EXPECT_STREQ(mapper->GetLastErrorMessage(), "") << v.what;
    EXPECT_EQ(mapper->GetLastLostRays(), 0) << v.what;
    if (reference.empty())
    {
      reference = pixels;
      continue;
    }
    // 8-bit output: a difference of 1 is rounding; more than 2/255 anywhere is not.
    const sqtest::ImageDifference d = sqtest::compareImages(reference, pixels, 2);
    EXPECT_EQ(d.fractionOver, 0.0) << v.what << ": largest difference " << d.maximum << "/255";
    std::cout << "| " << v.what << " | mean " << d.mean << "/255 | max " << d.maximum << "/255 |\n";
  }
}

} // namespace
