// Progress and abort of a geometry build (BuildProgress.h): fractions from 0 to 1 that never go
// back, and a stop request that leaves nothing half-built, on every backend.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "Backend.h"
#include "FaceSet.h"
#include "MeshGeometry.h"
#include "TestMeshes.h"

namespace
{

// 6 * 24^3 = 82,944 tetrahedra: more than the 2^16 cells between two reports of a loop, so
// every step reports from inside its loop as well as at its ends.
sq::Mesh reportingMesh() { return sqtest::boxOfTetrahedra(24, glm::dvec3(0), glm::dvec3(1)); }

TEST(BuildProgress, TheFaceSetReportsFromZeroToOneWithoutGoingBack)
{
  const sq::Mesh mesh = reportingMesh();
  std::vector<double> reports;
  const sq::FaceSet faces = sq::FaceSet::build(mesh, sq::BuildProgress([&](double fraction) {
    reports.push_back(fraction);
    return true;
  }));
  ASSERT_FALSE(reports.empty());
  EXPECT_EQ(reports.front(), 0.0);
  EXPECT_EQ(reports.back(), 1.0);
  EXPECT_TRUE(std::is_sorted(reports.begin(), reports.end()));
  // Each step reports at its ends, its chunked loops also inside.
  EXPECT_GE(reports.size(), 10u);
  // Reporting changes nothing of the result.
  const sq::FaceSet quiet = sq::FaceSet::build(mesh);
  EXPECT_EQ(faces.faces.size(), quiet.faces.size());
  EXPECT_EQ(faces.triangles, quiet.triangles);
}

TEST(BuildProgress, AStopRequestEndsTheFaceSetBuildWithBuildAborted)
{
  const sq::Mesh mesh = reportingMesh();
  double last = 0.0;
  EXPECT_THROW(sq::FaceSet::build(mesh, sq::BuildProgress([&](double fraction) {
    last = fraction;
    return fraction < 0.5;
  })),
    sq::BuildAborted);
  EXPECT_GE(last, 0.5);
  EXPECT_LT(last, 1.0);
}

TEST(BuildProgress, PartsMapOntoTheirRangeOfTheWhole)
{
  std::vector<double> reports;
  const sq::BuildProgress whole([&](double fraction) {
    reports.push_back(fraction);
    return true;
  });
  const sq::BuildProgress second = whole.part(0.5, 1.0).part(0.5, 1.0); // [0.75, 1]
  second.report(0.0);
  second.report(0.5);
  second.report(1.0);
  EXPECT_EQ(reports, (std::vector<double>{ 0.75, 0.875, 1.0 }));
}

sq::RenderResult renderOnce(sq::Backend& backend, const sq::Mesh& mesh)
{
  auto field = std::make_shared<sq::ScalarField>();
  field->setValues(sq::ScalarCentering::Point,
    sqtest::pointField(mesh, [](const glm::dvec3& p) { return p.x + p.y; }));
  backend.setScalars(field);
  backend.setTransferFunction(
    sq::TransferFunction::ramp(0.0, 2.0, glm::vec3(1), glm::vec3(1), 0.0f, 0.8f));
  sq::RenderRequest request;
  request.camera = sq::Camera::lookAt(glm::dvec3(2.5, 2.0, 1.8), glm::dvec3(0.5), glm::dvec3(0, 0, 1),
    30.0, 0.0, 0.1, 10.0, 24, 24);
  request.step = 1.0 / 64.0;
  request.threads = 1;
  return backend.render(request);
}

// A stop inside the backend's part (for Embree, during its BVH build, through its progress
// monitor): BuildAborted, no geometry held (a frame is refused), and a build after it renders
// what a backend that never stopped renders.
TEST(BuildProgress, AStoppedBackendBuildHoldsNothingAndTheNextBuildRendersAsUsual)
{
  const sq::Mesh mesh = reportingMesh();
  const auto geometry = sq::MeshGeometry::build(mesh);
  for (const sq::BackendKind kind : sqtest::backendsHere())
  {
    SCOPED_TRACE(sq::backendKindName(kind));
    std::unique_ptr<sq::Backend> backend = sq::createBackend(kind);
    // Embree: 0.3 is inside its BVH build; 1.0: the very last report, after the build is done.
    for (const double stopAt : { kind == sq::BackendKind::Embree ? 0.3 : 0.1, 1.0 })
    {
      std::vector<double> reports;
      EXPECT_THROW(backend->setGeometry(geometry, sq::BuildProgress([&](double fraction) {
        reports.push_back(fraction);
        return fraction < stopAt;
      })),
        sq::BuildAborted);
      ASSERT_FALSE(reports.empty());
      EXPECT_TRUE(std::is_sorted(reports.begin(), reports.end()));
      EXPECT_GE(reports.back(), stopAt); // the report that said stop was the last one
      if (stopAt < 1.0)
      {
        EXPECT_LT(reports.back(), 1.0); // it stopped the build before its end
      }
      EXPECT_THROW(renderOnce(*backend, mesh), std::invalid_argument);
    }

    backend->setGeometry(geometry);
    const sq::RenderResult after = renderOnce(*backend, mesh);
    std::unique_ptr<sq::Backend> fresh = sq::createBackend(kind);
    fresh->setGeometry(geometry);
    const sq::RenderResult expected = renderOnce(*fresh, mesh);
    ASSERT_EQ(after.rgba.size(), expected.rgba.size());
    EXPECT_TRUE(after.rgba == expected.rgba); // the same build of the same geometry: bit-equal
    EXPECT_GT(after.stats.samplesTotal, 0u);
  }
}

} // namespace
