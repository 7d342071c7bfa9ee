// The generated hard cases (Testing/HARD_CASES.md) on every backend of this build, by both
// traversal methods: no NaN or Inf pixel, no lost ray, the double-precision reference image
// (ReferenceRenderer.h) or the scene without the defect, the same image from run to run, and no
// speckles when the camera moves by 1e-6 of the scene's size.
#include <gtest/gtest.h>

#include "HardCaseCheck.h"
#include "MeshGeometry.h"
#include "TestMeshes.h"

namespace
{

class HardCase : public ::testing::TestWithParam<std::tuple<std::string, sq::BackendKind>>
{
};

TEST_P(HardCase, StableAndEqualToTheReference)
{
  sqtest::checkHardCase(sqtest::makeHardCase(std::get<0>(GetParam())), std::get<1>(GetParam()));
}

INSTANTIATE_TEST_SUITE_P(Generated, HardCase,
  ::testing::Combine(::testing::ValuesIn(sqtest::hardCaseNames()), ::testing::ValuesIn(sqtest::backendsOfThisBuild())),
  [](const ::testing::TestParamInfo<HardCase::ParamType>& info) {
    std::string name = std::get<0>(info.param) + "_" + sq::backendKindName(std::get<1>(info.param));
    for (char& ch : name)
      if (!std::isalnum(static_cast<unsigned char>(ch)))
        ch = '_';
    return name;
  });

// The sliver case is what it says: its smallest dihedral angle is at most 1e-4 degrees.
TEST(HardCaseMeshes, TheSliverIsThinEnough)
{
  const sqtest::HardCase c = sqtest::makeHardCase("sliver_1e-4_degrees");
  const double angle = sqtest::smallestDihedralDegrees(c.mesh, 0);
  EXPECT_LE(angle, 1e-4);
  EXPECT_GT(angle, 1e-5);
  // And the backends keep it: it is thin, not degenerate.
  const auto geometry = sq::MeshGeometry::build(sq::Mesh(c.mesh));
  EXPECT_EQ(geometry->faces.statistics.degenerateCellsDropped, 0u);
}

// The cases with defects have them: zero-volume cells are dropped, inverted ones re-oriented.
TEST(HardCaseMeshes, TheDefectsAreThere)
{
  const sqtest::HardCase zero = sqtest::makeHardCase("zero_volume_cells");
  EXPECT_EQ(sq::MeshGeometry::build(sq::Mesh(zero.mesh))->faces.statistics.degenerateCellsDropped,
    zero.mesh.cellCount() - zero.clean->cellCount());
  const sqtest::HardCase inverted = sqtest::makeHardCase("inverted_cells");
  EXPECT_EQ(sq::MeshGeometry::build(sq::Mesh(inverted.mesh))->faces.statistics.invertedCellsReoriented,
    inverted.mesh.cellCount() / 2);
}

} // namespace
