// Bad input to the core: each case is refused with a message that names the problem, and the
// backend stays usable afterwards (Testing/HARD_CASES.md, "Bad input").
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <limits>
#include <new>
#include <stdexcept>

#include "EmbreeBackend.h"
#include "MeshGeometry.h"
#include "TestMeshes.h"

#if defined(__SANITIZE_ADDRESS__)
#define SQ_UNDER_ADDRESS_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SQ_UNDER_ADDRESS_SANITIZER 1
#endif
#endif

namespace
{

std::string buildError(sq::Mesh mesh)
{
  try
  {
    sq::MeshGeometry::build(std::move(mesh));
  }
  catch (const std::invalid_argument& e)
  {
    return e.what();
  }
  return "";
}

TEST(BadInput, InvalidMeshesAreRefusedWithTheirProblem)
{
  EXPECT_NE(buildError(sq::Mesh{}).find("no 3D cells"), std::string::npos);

  sq::Mesh outOfRange = sqtest::twoTetrahedra();
  outOfRange.connectivity[2] = 99;
  EXPECT_NE(buildError(outOfRange).find("refers to point id 99"), std::string::npos);

  sq::Mesh negative = sqtest::twoTetrahedra();
  negative.connectivity[0] = -1;
  EXPECT_NE(buildError(negative).find("point id -1"), std::string::npos);

  sq::Mesh badOffsets = sqtest::twoTetrahedra();
  badOffsets.cellOffsets[1] = -4; // cell 0 would read before the connectivity
  EXPECT_NE(buildError(badOffsets).find("offsets"), std::string::npos);

  sq::Mesh nan = sqtest::twoTetrahedra();
  nan.points[1].y = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(buildError(nan).find("non-finite"), std::string::npos);

  sq::Mesh inf = sqtest::twoTetrahedra();
  inf.points[4].z = std::numeric_limits<double>::infinity();
  EXPECT_NE(buildError(inf).find("non-finite"), std::string::npos);

  sq::Mesh flat = sqtest::singleCell(sq::CellShape::Tetrahedron);
  flat.points[3] = flat.points[0];
  EXPECT_NE(buildError(flat).find("zero volume"), std::string::npos);

  // Beyond what float ray tracing holds (a fuzzed mesh spanned 1e86): refused, not traced.
  EXPECT_NE(buildError(sqtest::transformed(sqtest::twoTetrahedra(), 1e20, glm::dvec3(0))).find("rescale"),
    std::string::npos);
  EXPECT_NE(buildError(sqtest::transformed(sqtest::twoTetrahedra(), 1e-20, glm::dvec3(0))).find("rescale"),
    std::string::npos);
}

TEST(BadInput, ScalarsThatDoNotFitAreRefused)
{
  sq::EmbreeBackend backend;
  const auto geometry = sq::MeshGeometry::build(sqtest::twoTetrahedra());
  backend.setGeometry(geometry);
  auto field = std::make_shared<sq::ScalarField>();
  field->setValues(sq::ScalarCentering::Point, { 1.0f, 2.0f }); // 5 points
  backend.setScalars(field);
  backend.setTransferFunction(sq::TransferFunction::ramp(0, 1, glm::vec3(1), glm::vec3(1), 0.5f, 0.5f));
  sq::RenderRequest request;
  request.camera = sq::Camera::lookAt(glm::dvec3(3), glm::dvec3(0), glm::dvec3(0, 0, 1), 30, 0, 0.1, 10, 8, 8);
  request.step = 0.1;
  try
  {
    backend.render(request);
    ADD_FAILURE() << "2 scalars for 5 points were accepted";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("2 values, the mesh has 5 points"), std::string::npos) << e.what();
  }
}

// An image too large for memory: std::bad_alloc, and the backend renders the next frame. The
// address space is limited so that "too large" is a few GiB on any machine. (AddressSanitizer
// reserves terabytes of address space itself, so the limit cannot be set under it.)
TEST(BadInput, AnImageTooLargeForMemoryIsBadAllocAndTheBackendGoesOn)
{
#if defined(SQ_UNDER_ADDRESS_SANITIZER)
  GTEST_SKIP() << "address-space limits do not work under AddressSanitizer";
#else
  sq::EmbreeBackend backend;
  backend.setGeometry(sq::MeshGeometry::build(sqtest::twoTetrahedra()));
  auto field = std::make_shared<sq::ScalarField>();
  field->setValues(sq::ScalarCentering::Point, { 0.f, 1.f, 2.f, 3.f, 4.f });
  backend.setScalars(field);
  backend.setTransferFunction(sq::TransferFunction::ramp(0, 4, glm::vec3(1), glm::vec3(1), 0.5f, 0.5f));
  sq::RenderRequest request;
  request.step = 0.05;
  request.threads = 1;

  rlimit saved{};
  ASSERT_EQ(getrlimit(RLIMIT_AS, &saved), 0);
  rlimit limited = saved;
  limited.rlim_cur = rlim_t(8) << 30; // 8 GiB of address space: the 40000^2 image needs 25 GiB
  ASSERT_EQ(setrlimit(RLIMIT_AS, &limited), 0);
  request.camera = sq::Camera::lookAt(glm::dvec3(3), glm::dvec3(0), glm::dvec3(0, 0, 1), 30, 0, 0.1, 10, 40000, 40000);
  bool refused = false;
  try
  {
    backend.render(request);
  }
  catch (const std::bad_alloc&)
  {
    refused = true;
  }
  ASSERT_EQ(setrlimit(RLIMIT_AS, &saved), 0);
  EXPECT_TRUE(refused);

  request.camera = sq::Camera::lookAt(glm::dvec3(3), glm::dvec3(0), glm::dvec3(0, 0, 1), 30, 0, 0.1, 10, 16, 16);
  const sq::RenderResult result = backend.render(request);
  EXPECT_GT(result.stats.samplesTotal, 0u);
#endif
}

} // namespace
