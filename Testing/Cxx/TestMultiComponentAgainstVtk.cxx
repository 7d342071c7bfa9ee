// Multi-component scalars as VTK renders them: the scenes of VTK's own regression test for
// unstructured volume mappers (ExerciseUnstructuredGridRayCastMapper: vtkImageMandelbrotSource
// over a 3 x 3 x 3 extent, tetrahedralized, azimuth 20, elevation 15, zoom 1.5), through
// vtkUnstructuredGridVolumeRayCastMapper and ours, point and cell data, on both backends:
//   - independent components: the "Result" vector Iterations * iHat + (10 - Iterations) * jHat
//     (three components, the third 0), a colour and opacity function for each;
//   - dependent components: RGBA scalars classified from Iterations by the RGB property (the
//     test's vtkClassifyVolume), through a property with IndependentComponentsOff and no
//     functions set.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "EmbreeBackend.h"
#include "MeshGeometry.h"
#include "ReferenceRenderer.h"
#include "VtkTestScenes.h"
#include "vtkSegmentQueryConversion.h"
#include "vtkSegmentQueryVolumeMapper.h"

#include "vtkAlgorithmOutput.h"
#include "vtkArrayCalculator.h"
#include "vtkAssignAttribute.h"
#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataSetTriangleFilter.h"
#include "vtkDoubleArray.h"
#include "vtkImageMandelbrotSource.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPointDataToCellData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridPartialPreIntegration.h"
#include "vtkUnstructuredGridVolumeRayCastMapper.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

namespace
{

enum class Scene
{
  Independent,
  Dependent,
};

// The test's mesh: 27 points, 40 tetrahedra, "Iterations" 0 to 10 (or "Result"), point or cell data.
vtkSmartPointer<vtkUnstructuredGrid> mandelbrotGrid(bool vector, bool cellData)
{
  vtkNew<vtkImageMandelbrotSource> source;
  source->SetWholeExtent(0, 2, 0, 2, 0, 2);
  source->SetSizeCX(2, 2, 2, 2);
  source->SetMaximumNumberOfIterations(10);
  vtkNew<vtkDataSetTriangleFilter> tetrahedra;
  tetrahedra->SetInputConnection(source->GetOutputPort());
  vtkAlgorithmOutput* port = tetrahedra->GetOutputPort();
  vtkNew<vtkArrayCalculator> calculator;
  vtkNew<vtkAssignAttribute> assign;
  if (vector)
  {
    calculator->AddScalarArrayName("Iterations");
    calculator->SetResultArrayName("Result");
    calculator->SetFunction("Iterations*iHat + (10-Iterations)*jHat");
    calculator->SetInputConnection(port);
    assign->Assign(vtkDataSetAttributes::VECTORS, vtkDataSetAttributes::SCALARS, vtkAssignAttribute::POINT_DATA);
    assign->SetInputConnection(calculator->GetOutputPort());
    port = assign->GetOutputPort();
  }
  vtkNew<vtkPointDataToCellData> toCells;
  if (cellData)
  {
    toCells->SetInputConnection(port);
    toCells->PassPointDataOff();
    port = toCells->GetOutputPort();
  }
  port->GetProducer()->Update();
  vtkSmartPointer<vtkUnstructuredGrid> grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->ShallowCopy(vtkUnstructuredGrid::SafeDownCast(port->GetProducer()->GetOutputDataObject(0)));
  return grid;
}

// The test's RGB property: HSV colours with wrap over 0 to 10, opacity 0 to 1 over 0 to 10.
vtkSmartPointer<vtkVolumeProperty> rgbProperty(double unitDistance)
{
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0.0, 0.0);
  opacity->AddPoint(10.0, 1.0);
  vtkNew<vtkColorTransferFunction> colour;
  colour->SetColorSpaceToHSV();
  colour->HSVWrapOn();
  colour->AddHSVPoint(0.0, 4.0 / 6.0, 1.0, 1.0);
  colour->AddHSVPoint(4.0, 2.0 / 6.0, 1.0, 1.0);
  colour->AddHSVPoint(6.0, 1.0 / 6.0, 1.0, 1.0);
  colour->AddHSVPoint(10.0, 5.0 / 6.0, 1.0, 1.0);
  auto property = vtkSmartPointer<vtkVolumeProperty>::New();
  property->SetColor(colour);
  property->SetScalarOpacity(opacity);
  property->SetInterpolationTypeToLinear();
  property->SetScalarOpacityUnitDistance(unitDistance);
  return property;
}

// The test's multiple transfer functions, red, cyan and a third, transparent, with the opacity
// ramps widened to the whole range: the test's red rises from 0 to 1 over 2.9 to 3.0 and its
// cyan from 0 to 0.5 over 4.9 to 5.0; here over 0 to 10. Through steps that sharp VTK's mapper
// and ours disagree on point data with one component as with several (the red step alone: mean
// intensity 20 against our 43, ours the same sampled at 1/50 of a cell and integrated exactly,
// every VTK integrator alike; ramps over 2 to 6 and 3 to 8: 81 against 91), which is VTK's
// integration error through steep functions (SteepFunction.IsIntegratedAsTheExactReference...:
// ours is the exact reference's there), not the mixing of components this test is about.
vtkSmartPointer<vtkVolumeProperty> multiFunctionProperty()
{
  auto property = vtkSmartPointer<vtkVolumeProperty>::New();
  property->SetInterpolationTypeToLinear();
  property->SetScalarOpacityUnitDistance(0.75);
  const double colours[3][3] = { { 1, 0, 0 }, { 0, 1, 1 }, { 0, 0, 0 } };
  const double ramps[3][4] = { { 0.0, 0.0, 10.0, 1.0 }, { 0.0, 0.0, 10.0, 0.5 }, { 0.0, 0.0, 0.0, 0.0 } };
  for (int c = 0; c < 3; ++c)
  {
    vtkNew<vtkColorTransferFunction> rgb;
    rgb->AddRGBPoint(0.0, colours[c][0], colours[c][1], colours[c][2]);
    property->SetColor(c, rgb);
    vtkNew<vtkPiecewiseFunction> a;
    a->AddPoint(ramps[c][0], ramps[c][1]);
    if (ramps[c][2] != ramps[c][0])
      a->AddPoint(ramps[c][2], ramps[c][3]);
    property->SetScalarOpacity(c, a);
    property->SetScalarOpacityUnitDistance(c, 0.75);
  }
  return property;
}

// vtkClassifyVolume of the test: RGBA from Iterations through `property`, as the scalars.
void classify(vtkUnstructuredGrid* grid, bool cellData, vtkVolumeProperty* property)
{
  vtkDataSetAttributes* attributes =
    cellData ? static_cast<vtkDataSetAttributes*>(grid->GetCellData()) : grid->GetPointData();
  vtkDataArray* iterations = attributes->GetScalars();
  vtkNew<vtkDoubleArray> rgba;
  rgba->SetName("RGBA");
  rgba->SetNumberOfComponents(4);
  rgba->SetNumberOfTuples(iterations->GetNumberOfTuples());
  for (vtkIdType i = 0; i < iterations->GetNumberOfTuples(); ++i)
  {
    const double x = iterations->GetComponent(i, 0);
    double c[4];
    property->GetRGBTransferFunction()->GetColor(x, c);
    c[3] = property->GetScalarOpacity()->GetValue(x);
    rgba->SetTuple(i, c);
  }
  attributes->SetScalars(rgba);
}

std::vector<unsigned char> render(vtkUnstructuredGridVolumeMapper* mapper, vtkVolumeProperty* property)
{
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);
  vtkNew<vtkRenderer> renderer;
  renderer->AddVolume(volume);
  renderer->SetBackground(0.0, 0.0, 0.0);
  renderer->ResetCamera();
  renderer->GetActiveCamera()->Azimuth(20.0);
  renderer->GetActiveCamera()->Elevation(15.0);
  renderer->GetActiveCamera()->Zoom(1.5);
  vtkNew<vtkRenderWindow> window;
  window->SetSize(150, 150);
  window->SetMultiSamples(0);
  window->AddRenderer(renderer);
  window->Render();
  vtkNew<vtkUnsignedCharArray> pixels;
  window->GetPixelData(0, 0, 149, 149, 0, pixels);
  return std::vector<unsigned char>(pixels->GetPointer(0), pixels->GetPointer(0) + 150 * 150 * 3);
}

double meanIntensity(const std::vector<unsigned char>& pixels)
{
  double sum = 0.0;
  for (unsigned char p : pixels)
    sum += p;
  return sum / double(pixels.size());
}

// VTK's mapper integrates each tetrahedron exactly (partial pre-integration for point data, the
// homogeneous integrator for cell data); ours samples at 1/50 of the mean cell size, whose
// opacity error is tau * step per unit opacity (TestAnalyticImages), under 1/255 here. What is
// left is the silhouette and the cells' edges, where the two mappers' rays differ by sub-pixel
// amounts (measured: means 1.3/255 to 1.8/255, 1.0% to 1.7% of the pixels over 16/255). Hence a
// mean under 3/255 and at most 3% of the pixels over 16/255; the images being far from black
// rules out two empty ones agreeing.
void compareWithVtk(Scene scene, bool cellData)
{
  vtkSmartPointer<vtkUnstructuredGrid> grid = mandelbrotGrid(scene == Scene::Independent, cellData);
  vtkSmartPointer<vtkVolumeProperty> property;
  if (scene == Scene::Independent)
    property = multiFunctionProperty();
  else
  {
    // VTK's homogeneous integrator (cell data) takes the fourth component as the attenuation
    // itself, its linear ones (point data) divide it by the unit distance, as we do for both:
    // with a unit distance of 1 (the test has 0.75) the two readings agree.
    const double unitDistance = cellData ? 1.0 : 0.75;
    classify(grid, cellData, rgbProperty(unitDistance));
    property = vtkSmartPointer<vtkVolumeProperty>::New();
    property->SetInterpolationTypeToLinear();
    property->SetScalarOpacityUnitDistance(unitDistance);
    property->IndependentComponentsOff();
  }
  vtkNew<vtkUnstructuredGridVolumeRayCastMapper> theirs;
  theirs->SetInputData(grid);
  if (scene == Scene::Independent && !cellData)
  {
    // For independent point data VTK's mapper picks vtkUnstructuredGridPreIntegration, whose
    // tables blend the components' colours by an ad hoc rule (each scaled by 1 - alpha / 2 of the
    // other); its homogeneous, linear and partial pre-integration integrators mix them as clouds
    // of particles, as we do. Its partial pre-integration, then (the test runs every integrator).
    vtkNew<vtkUnstructuredGridPartialPreIntegration> integrator;
    theirs->SetRayIntegrator(integrator);
  }
  const std::vector<unsigned char> reference = render(theirs, property);
  for (int backend : { vtkSegmentQueryVolumeMapper::BACKEND_EMBREE, vtkSegmentQueryVolumeMapper::BACKEND_VULKAN })
  {
    SCOPED_TRACE(backend == vtkSegmentQueryVolumeMapper::BACKEND_EMBREE ? "embree" : "vulkan");
    vtkNew<vtkSegmentQueryVolumeMapper> ours;
    ours->SetBackend(backend);
    ours->SetInputData(grid);
    ours->SetAutomaticSampleDistanceFactor(0.02);
    const std::vector<unsigned char> pixels = render(ours, property);
    if (std::string(ours->GetLastErrorMessage()).find("Vulkan") != std::string::npos)
    {
      std::cout << "Vulkan not checked: " << ours->GetLastErrorMessage() << "\n";
      continue;
    }
    EXPECT_STREQ(ours->GetLastErrorMessage(), "");
    EXPECT_STREQ(ours->GetLastWarningMessage(), "");
    const std::string statistics = ours->GetLastRenderStatisticsJSON();
    EXPECT_NE(statistics.find(scene == Scene::Independent ? "\"scalar_components\": \"3 independent components, a function each\""
                                                          : "\"scalar_components\": \"4 dependent components: RGB and opacity\""),
      std::string::npos)
      << statistics;
    const sqtest::ImageDifference d = sqtest::compareImages(pixels, reference, 16);
    std::cout << (scene == Scene::Independent ? "independent" : "dependent RGBA") << (cellData ? ", cell" : ", point")
              << " data: mean " << d.mean << "/255, max " << d.maximum << "/255, over 16/255: " << 100.0 * d.fractionOver
              << "% (VTK's mean intensity " << meanIntensity(reference) << ", ours " << meanIntensity(pixels) << ")\n";
    EXPECT_LT(d.mean, 3.0);
    EXPECT_LT(d.fractionOver, 0.03);
    EXPECT_GT(meanIntensity(reference), 20.0);
  }
}

// Through the test's steep red step (opacity 0 to 1 over 2.9 to 3.0 of Iterations' 0 to 10, one
// component, point data) VTK's mapper and ours differ by a factor of two in mean intensity
// (multiFunctionProperty says so). The exact reference (Testing/Oracle: each cell's segment by
// clipping, integrated in double through the table's every interval, no face set, no traversal)
// sides with ours: our exact integration matches it to 1e-4 at every pixel (float and the
// pre-integration table's lookup; measured 4.5e-6), so the factor of two is VTK's error.
TEST(SteepFunction, IsIntegratedAsTheExactReferenceIntegratesIt)
{
  vtkSmartPointer<vtkUnstructuredGrid> grid = mandelbrotGrid(false, false);
  sq::Mesh mesh;
  sq::ScalarField field;
  std::string error;
  ASSERT_TRUE(vtkSegmentQueryConversion::ConvertForCore(grid, "Iterations", false, mesh, field, error)) << error;
  vtkNew<vtkVolumeProperty> property;
  vtkNew<vtkColorTransferFunction> red;
  red->AddRGBPoint(0.0, 1.0, 0.0, 0.0);
  vtkNew<vtkPiecewiseFunction> step;
  step->AddPoint(2.9, 0.0);
  step->AddPoint(3.0, 1.0);
  property->SetColor(red);
  property->SetScalarOpacity(step);
  property->SetScalarOpacityUnitDistance(0.75);
  const double range[2] = { field.rangeMin, field.rangeMax };
  const sq::TransferFunction tf = vtkSegmentQueryConversion::ConvertTransferFunction(property, range);
  auto shared = std::make_shared<sq::ScalarField>(field);
  const auto geometry = sq::MeshGeometry::build(std::move(mesh));
  sq::EmbreeBackend backend;
  backend.setGeometry(geometry);
  backend.setScalars(shared);
  backend.setTransferFunction(tf);
  sq::RenderRequest request;
  const glm::dvec3 centre = 0.5 * (geometry->boundsLower + geometry->boundsUpper);
  request.camera = sq::Camera::lookAt(centre + glm::dvec3(4.0, -3.0, 2.5), centre, glm::dvec3(0, 0, 1), 30.0, 0.0, 0.1,
    30.0, 64, 64);
  request.method = sq::TraversalMethod::Hybrid;
  request.integration = sq::Integration::Exact;
  request.earlyTerminationOpacity = 1.0f; // the reference integrates the whole ray
  request.step = geometry->meanCellSize / 50.0; // exact integration takes none; the request needs one
  const sq::RenderResult exact = backend.render(request);
  const sq::ReferenceImage reference = sq::renderExactReference(geometry->mesh, *shared, tf, request);
  double largest = 0.0, alpha = 0.0;
  for (std::size_t i = 0; i < exact.rgba.size(); ++i)
  {
    for (int c = 0; c < 4; ++c)
      largest = std::max(largest, std::abs(double(exact.rgba[i][c]) - reference.rgba[i][c]));
    alpha += reference.rgba[i].a;
  }
  std::cout << "steep step: exact integration against the exact reference: largest difference " << largest
            << ", mean opacity " << alpha / double(exact.rgba.size()) << "\n";
  EXPECT_LT(largest, 1e-4);
  EXPECT_GT(alpha / double(exact.rgba.size()), 0.05);
}

TEST(AgainstVtk, IndependentComponentsEachThroughTheirOwnFunctionsPointData) { compareWithVtk(Scene::Independent, false); }
TEST(AgainstVtk, IndependentComponentsEachThroughTheirOwnFunctionsCellData) { compareWithVtk(Scene::Independent, true); }
TEST(AgainstVtk, DependentRgbaComponentsPointData) { compareWithVtk(Scene::Dependent, false); }
TEST(AgainstVtk, DependentRgbaComponentsCellData) { compareWithVtk(Scene::Dependent, true); }

} // namespace
