// Point location and the two traversal methods on meshes with known answers.
#include <gtest/gtest.h>

#include <optional>
#include <random>

#include <sched.h>

#include <glm/ext/matrix_clip_space.hpp>
#include <glm/ext/matrix_transform.hpp>

#include "Backend.h"
#include "CellGeometry.h"
#include "EmbreeBackend.h"
#include "MeshGeometry.h"
#include "Parallel.h"
#include "RayTraversal.h"
#include "TestMeshes.h"

namespace
{

// Points drawn inside known cells are found in them; points outside are found in none.
TEST(PointQuery, FindsTheCellHoldingAPointAndNothingOutside)
{
  const sq::Mesh source = sqtest::mixedCells(2);
  auto geometry = sq::MeshGeometry::build(sq::Mesh(source));
  sq::EmbreeBackend backend;
  backend.setGeometry(geometry);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.1, 0.9);
  for (std::size_t c = 0; c < source.cellCount(); ++c)
  {
    const sq::CellShape shape = source.cellShapes[c];
    double w[8];
    glm::dvec3 pc = sq::clampToParametricDomain(shape, glm::dvec3(unit(rng), unit(rng), unit(rng)));
    if (shape != sq::CellShape::Hexahedron)
      pc = 0.6 * pc + 0.4 * sq::parametricCenter(shape); // keep away from the faces of simplices
    sq::shapeFunctions(shape, pc, w);
    glm::dvec3 p(0.0);
    for (int k = 0; k < sq::vertexCount(shape); ++k)
      p += w[k] * source.points[source.cellVertices(c)[k]];
    EXPECT_EQ(backend.findCell(p), static_cast<std::int32_t>(c)) << sq::cellShapeName(shape);
  }
  // Outside: beyond every side of the domain, and in the empty space beside the upper block.
  for (const glm::dvec3& world : { glm::dvec3(-0.5, 0.5, 0.5), glm::dvec3(3.5, 0.5, 0.5),
         glm::dvec3(1.5, -0.5, 0.5), glm::dvec3(0.5, 0.5, 1.5), glm::dvec3(2.5, 0.5, 1.5),
         glm::dvec3(1.5, 0.5, 2.5) })
  {
    EXPECT_EQ(backend.findCell(world - source.origin), -1);
  }
}

struct Scene
{
  std::shared_ptr<const sq::MeshGeometry> geometry;
  sq::EmbreeBackend backend;
  sq::RenderRequest request;
};

void setUp(Scene& scene, sq::Mesh mesh, double stepFraction)
{
  auto field = std::make_shared<sq::ScalarField>();
  field->setValues(sq::ScalarCentering::Point, sqtest::pointField(mesh, [](const glm::dvec3& p) {
    return std::sin(3.0 * p.x) + p.y * p.z;
  }));
  scene.geometry = sq::MeshGeometry::build(std::move(mesh));
  scene.backend.setGeometry(scene.geometry);
  scene.backend.setScalars(field);
  sq::TransferFunction tf = sq::TransferFunction::ramp(field->rangeMin, field->rangeMax,
    glm::vec3(0.1, 0.2, 0.9), glm::vec3(0.9, 0.3, 0.1), 0.05f, 0.9f);
  tf.unitDistance = 0.5;
  scene.backend.setTransferFunction(tf);
  const glm::dvec3 lower = scene.geometry->boundsLower, upper = scene.geometry->boundsUpper;
  const glm::dvec3 centre = 0.5 * (lower + upper);
  const double radius = 0.5 * glm::length(upper - lower);
  scene.request.camera = sq::Camera::lookAt(centre + radius * glm::dvec3(1.2, -2.1, 1.4), centre,
    glm::dvec3(0, 0, 1), 30.0, 0.0, 0.1 * radius, 10.0 * radius, 48, 48);
  scene.request.step = stepFraction * scene.geometry->meanCellSize;
}

// Segment and point query sample the same positions in the same cells: their images agree up
// to float rounding of positions right at faces, where a sample may be given to either of the
// two cells (same value for point data, to 1e-6). The largest difference allowed, 1e-4, is two
// orders above what that rounding can change in an opacity-weighted sum of ~100 samples.
TEST(Traversal, SegmentPointAndHybridGiveTheSameImage)
{
  for (int which = 0; which < 3; ++which)
  {
    Scene segment, point, hybrid;
    auto make = [&]() {
      return which == 0 ? sqtest::mixedCells(3) : which == 1 ? sqtest::uShape(3)
                                                            : sqtest::boxOfTetrahedra(5, glm::dvec3(0), glm::dvec3(1));
    };
    setUp(segment, make(), 0.25);
    setUp(point, make(), 0.25);
    setUp(hybrid, make(), 0.25);
    segment.request.method = sq::TraversalMethod::Segment;
    point.request.method = sq::TraversalMethod::Point;
    hybrid.request.method = sq::TraversalMethod::Hybrid;
    const sq::RenderResult a = segment.backend.render(segment.request);
    const sq::RenderResult b = point.backend.render(point.request);
    const sq::RenderResult h = hybrid.backend.render(hybrid.request);
    // The hybrid method takes the same samples in the same cells as segment query (a walked
    // exit is the plane the query's face lies in): the same image to float rounding, fewer
    // queries, and every cell crossed either queried or walked into.
    EXPECT_LT(sqtest::largestDifference(a, h), 1e-4) << "mesh " << which;
    EXPECT_EQ(h.stats.samplesTotal, a.stats.samplesTotal) << "mesh " << which;
    EXPECT_EQ(h.stats.cellsCrossed, a.stats.cellsCrossed) << "mesh " << which;
    EXPECT_LT(h.stats.queriesTotal, a.stats.queriesTotal) << "mesh " << which;
    EXPECT_GT(h.stats.walkedCells, 0u) << "mesh " << which;
    EXPECT_EQ(h.stats.lostRays, 0u);
    EXPECT_LT(sqtest::largestDifference(a, b), 1e-4) << "mesh " << which;
    EXPECT_EQ(a.stats.samplesTotal, b.stats.samplesTotal) << "mesh " << which;
    EXPECT_EQ(a.stats.lostRays, 0u);
    // One query per cell crossed (plus re-entries) instead of one per sample.
    EXPECT_LT(a.stats.queriesTotal, b.stats.queriesTotal);
  }
}

// Hexahedra with warped inner faces (points jittered by up to 10% of the spacing) are not convex:
// each warped quad folds one of its two triangles in. The build finds them star-shaped
// (FaceSet::CellStarShaped), and the hybrid method walks through them by their triangles
// (exitStarShapedCell): the same samples in the same cells as segment query, the same image to
// float rounding (1e-4, as above), and most cells walked into instead of queried.
TEST(Traversal, HybridWalksThroughStarShapedCells)
{
  const sq::Mesh warped = sqtest::jitterPoints(sqtest::boxOfHexahedra(6, glm::dvec3(0), glm::dvec3(1)), 1.0 / 6, 0.1, 11);
  Scene segment, hybrid;
  setUp(segment, sq::Mesh(warped), 0.25);
  setUp(hybrid, sq::Mesh(warped), 0.25);
  const sq::FaceSet& faces = hybrid.geometry->faces;
  std::size_t starShaped = 0, convex = 0;
  for (std::size_t c = 0; c < faces.cellForm.size(); ++c)
  {
    starShaped += faces.cellForm[c] == sq::FaceSet::CellStarShaped ? 1 : 0;
    convex += faces.convex(c) ? 1 : 0;
  }
  EXPECT_GT(starShaped, faces.cellForm.size() / 2); // most of the 216 cells have a warped face
  EXPECT_EQ(starShaped + convex, faces.cellForm.size()); // none folded or self-overlapping
  segment.request.method = sq::TraversalMethod::Segment;
  hybrid.request.method = sq::TraversalMethod::Hybrid;
  const sq::RenderResult a = segment.backend.render(segment.request);
  const sq::RenderResult h = hybrid.backend.render(hybrid.request);
  EXPECT_LT(sqtest::largestDifference(a, h), 1e-4);
  EXPECT_EQ(h.stats.samplesTotal, a.stats.samplesTotal);
  EXPECT_EQ(h.stats.cellsCrossed, a.stats.cellsCrossed);
  EXPECT_EQ(h.stats.lostRays, 0u);
  EXPECT_GT(2 * h.stats.walkedCells, h.stats.cellsCrossed); // most transitions walked
  EXPECT_LT(4 * h.stats.queriesTotal, a.stats.queriesTotal);
}

// Whether p lies inside the polyhedron bounded by `cell`'s face triangles, by the parity of the
// triangles a ray from p crosses (Moller-Trumbore in double): independent of the centroid and
// of exitStarShapedCell. Unset where two ray directions disagree (p next to the boundary).
std::optional<bool> insideByParity(const sq::MeshGeometry& geometry, std::int32_t cell, const glm::dvec3& p)
{
  const sq::FaceSet& faces = geometry.faces;
  const auto crossings = [&](const glm::dvec3& d) {
    int count = 0;
    const sq::IndexRange entries = faces.cellFaceRange(cell);
    for (std::uint32_t k = entries.begin; k < entries.end; ++k)
    {
      const sq::IndexRange triangles = faces.triangleRange(faces.cellFace(k));
      for (std::uint32_t t = triangles.begin; t < triangles.end; ++t)
      {
        const glm::u32vec3& v = faces.triangles[t];
        const glm::dvec3 a = geometry.mesh.points[v.x], e1 = geometry.mesh.points[v.y] - a,
                         e2 = geometry.mesh.points[v.z] - a;
        const glm::dvec3 h = glm::cross(d, e2);
        const double det = glm::dot(e1, h);
        if (std::abs(det) < 1e-14)
          continue;
        const glm::dvec3 s = p - a;
        const double u = glm::dot(s, h) / det;
        const glm::dvec3 q = glm::cross(s, e1);
        const double w = glm::dot(d, q) / det;
        count += u >= 0.0 && w >= 0.0 && u + w <= 1.0 && glm::dot(e2, q) / det > 0.0 ? 1 : 0;
      }
    }
    return count % 2 == 1;
  };
  const bool first = crossings(glm::normalize(glm::dvec3(0.31, 0.57, 0.76)));
  const bool second = crossings(glm::normalize(glm::dvec3(-0.62, 0.21, 0.45)));
  if (first != second)
    return std::nullopt;
  return first;
}

// A query's claim that a star-shaped cell holds a point is checked along the ray from the
// cell's centroid (claimHolds, starShapedCellHolds), no longer by its vertices' box alone: over
// points drawn in the boxes of the warped cells of the test above, claimHolds agrees with the
// parity of the cell's own triangles wherever a point is clear of them (a millionth of the
// spacing; the face tolerance is a millionth of the diagonal), and the box alone would have
// accepted points outside (the case it left open).
TEST(Traversal, AClaimOnAStarShapedCellIsCheckedAgainstItsTriangles)
{
  auto geometry = sq::MeshGeometry::build(
    sqtest::jitterPoints(sqtest::boxOfHexahedra(6, glm::dvec3(0), glm::dvec3(1)), 1.0 / 6, 0.1, 11));
  const sq::Mesh& mesh = geometry->mesh;
  const double tolerance = geometry->faceTolerance();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::size_t checked = 0, outsideInBox = 0;
  for (std::size_t c = 0; c < mesh.cellCount(); ++c)
  {
    if (geometry->faces.cellForm[c] != sq::FaceSet::CellStarShaped)
      continue;
    const std::int32_t* ids = mesh.cellVertices(c);
    glm::dvec3 lower = mesh.points[ids[0]], upper = lower;
    for (int i = 1; i < 8; ++i)
    {
      lower = glm::min(lower, mesh.points[ids[i]]);
      upper = glm::max(upper, mesh.points[ids[i]]);
    }
    for (int i = 0; i < 40; ++i)
    {
      const glm::dvec3 p = lower + glm::dvec3(unit(rng), unit(rng), unit(rng)) * (upper - lower);
      const std::optional<bool> inside = insideByParity(*geometry, static_cast<std::int32_t>(c), p);
      // Clear of the boundary: the same verdict a spacing / 1e6 to either side along x, y, z.
      bool clear = inside.has_value();
      for (int axis = 0; axis < 3 && clear; ++axis)
      {
        for (double side : { -1.0, 1.0 })
        {
          glm::dvec3 q = p;
          q[axis] += side * 1e-6 / 6.0;
          clear = clear && insideByParity(*geometry, static_cast<std::int32_t>(c), q) == inside;
        }
      }
      if (!clear)
        continue;
      ++checked;
      outsideInBox += *inside ? 0 : 1;
      EXPECT_EQ(sq::traversal::claimHolds(sq::traversal::MeshScene{ *geometry }, static_cast<std::int32_t>(c), p, tolerance), *inside)
        << "cell " << c << " point (" << p.x << ", " << p.y << ", " << p.z << ")";
    }
  }
  EXPECT_GT(checked, 1000u);
  EXPECT_GT(outsideInBox, 100u); // points the box alone accepted
}

// exitTetrahedron takes a tetrahedron's planes from its own vertices, exitCell from its faces'
// triangles: the same planes, so the same exit face, distance and verdict on rays from inside
// random cells, also where the cell is inverted (its winding reversed: reoriented by the face set).
// Distances agree to 1e-12 of the cell size (the planes are the same, anchored at other
// vertices: a few double roundings); the verdicts could differ only where a margin is within that
// of the tolerance (none of these rays). Skipping the face the ray came in through (the walk
// knows it) changes nothing.
TEST(Traversal, ATetrahedronsExitFromItsVerticesIsItsFacesExit)
{
  const sq::Mesh jittered = sqtest::jitterPoints(sqtest::boxOfTetrahedra(5, glm::dvec3(0), glm::dvec3(1)), 0.2, 0.2, 5);
  const sq::Mesh mesh = sqtest::invertCells(jittered, [](std::size_t c) { return c % 3 == 0; });
  auto geometry = sq::MeshGeometry::build(sq::Mesh(mesh));
  const double tolerance = geometry->faceTolerance();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(0.05, 0.95), angle(-1.0, 1.0);
  std::size_t compared = 0, clear = 0;
  for (std::size_t c = 0; c < mesh.cellCount(); ++c)
  {
    ASSERT_TRUE(geometry->faces.walkableTetrahedron(c));
    const std::int32_t* ids = geometry->mesh.cellVertices(c);
    for (int r = 0; r < 8; ++r)
    {
      double w[4] = { unit(rng), unit(rng), unit(rng), unit(rng) };
      const double sum = w[0] + w[1] + w[2] + w[3];
      sq::Ray ray;
      ray.origin = glm::dvec3(0.0);
      for (int i = 0; i < 4; ++i)
      {
        ray.origin += w[i] / sum * geometry->mesh.points[ids[i]];
      }
      ray.direction = glm::normalize(glm::dvec3(angle(rng), angle(rng), angle(rng)));
      const auto cell = static_cast<std::int32_t>(c);
      const sq::traversal::MeshScene scene{ *geometry };
      using sq::traversal::CellExit;
      const CellExit faces = sq::traversal::exitCell(scene, cell, ray.origin, ray.direction, 0.0, tolerance);
      const CellExit vertices =
        sq::traversal::exitTetrahedron(scene, cell, ray.origin, ray.direction, 0.0, tolerance, SQ_NO_FACE);
      EXPECT_EQ(vertices.cellAfter, faces.cellAfter) << "cell " << c;
      EXPECT_NEAR(vertices.distance, faces.distance, 1e-12);
      EXPECT_EQ(vertices.clear, faces.clear) << "cell " << c;
      EXPECT_EQ(vertices.face, faces.face) << "cell " << c;
      // The walk skips the face it came in through: where the reversed ray leaves the cell.
      const CellExit entry = sq::traversal::exitCell(scene, cell, ray.origin, -ray.direction, 0.0, tolerance);
      const CellExit skipping =
        sq::traversal::exitTetrahedron(scene, cell, ray.origin, ray.direction, 0.0, tolerance, entry.face);
      EXPECT_EQ(skipping.face, faces.face) << "cell " << c;
      EXPECT_EQ(skipping.distance, vertices.distance);
      EXPECT_EQ(skipping.clear, vertices.clear);
      ++compared;
      clear += faces.clear ? 1 : 0;
    }
  }
  EXPECT_EQ(compared, 8 * mesh.cellCount());
  EXPECT_GT(clear, compared * 9 / 10); // rays from inside a cell: nearly all exits are clear
}

// A scene that counts the cells whose exits the traversal computes (each exitCell asks for its
// cell's faces once): found by argument-dependent lookup, preferred to the template accessor.
struct CountingScene : sq::traversal::MeshScene
{
  mutable std::size_t cellsAsked = 0;
};
sq::traversal::uvec2 cellFaceEntries(const CountingScene& s, int cell)
{
  ++s.cellsAsked;
  const sq::IndexRange r = s.geometry.faces.cellFaceRange(static_cast<std::size_t>(cell));
  return sq::traversal::uvec2(r.begin, r.end);
}

// The check walk of a query that said "outside" (walkToDistance) ends where it goes round in a
// circle: through cells that are not convex exitCell's planes can lead from cell to cell with the
// ray going no further (a warped face's two triangles each facing along the ray from one side,
// four cells around an edge), and such a walk ran its 4096 steps (on can.vtu two thirds of a
// frame). Over rays from the centroids of badly warped hexahedra no walk now takes more steps
// than there are cells; the walk's answer in a circle was -1 before and is -1 now.
TEST(Traversal, TheCheckWalkStopsWhereItGoesRoundInACircle)
{
  // Jitter of 0.45 of the spacing: most cells are not convex (star-shaped or not walkable).
  auto geometry = sq::MeshGeometry::build(
    sqtest::jitterPoints(sqtest::boxOfHexahedra(6, glm::dvec3(0), glm::dvec3(1)), 1.0 / 6, 0.45, 7));
  const sq::Mesh& mesh = geometry->mesh;
  std::size_t notConvex = 0;
  for (std::size_t c = 0; c < mesh.cellCount(); ++c)
    notConvex += geometry->faces.convex(c) ? 0 : 1;
  EXPECT_GT(notConvex, mesh.cellCount() / 2);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(-1.0, 1.0);
  std::size_t longest = 0, walks = 0;
  for (std::size_t c = 0; c < mesh.cellCount(); ++c)
  {
    const std::int32_t* ids = mesh.cellVertices(c);
    glm::dvec3 centroid(0.0);
    for (int i = 0; i < 8; ++i)
      centroid += mesh.points[ids[i]] / 8.0;
    for (int r = 0; r < 64; ++r)
    {
      // Rays along a grid plane's diagonals graze the folds most often.
      glm::dvec3 direction(angle(rng), angle(rng), 0.05 * angle(rng));
      const int axis = r % 3;
      std::swap(direction.z, direction[axis]);
      direction = glm::normalize(direction);
      const CountingScene scene{ { *geometry } };
      sq::traversal::CellExit exit;
      sq::traversal::walkToDistance(scene, static_cast<int>(c), 0.0, centroid, direction, 10.0, geometry->faceTolerance(), exit);
      longest = std::max(longest, scene.cellsAsked);
      ++walks;
    }
  }
  EXPECT_EQ(walks, 64 * mesh.cellCount());
  EXPECT_LT(longest, mesh.cellCount());
}

// A frame's rays are independent: one thread, two, and the threads this process may use (its
// CPU affinity honoured) give the same image bit for bit and the same counts. The frames run on
// TBB's pool; changing the thread count between frames changes the team, not the result.
TEST(Traversal, TheThreadCountChangesNothingButTheTime)
{
  Scene scene;
  setUp(scene, sqtest::mixedCells(3), 0.25);
  cpu_set_t affinity;
  ASSERT_EQ(sched_getaffinity(0, sizeof(affinity), &affinity), 0);
  EXPECT_EQ(sq::availableThreads(), CPU_COUNT(&affinity));
  scene.request.threads = 1;
  const sq::RenderResult one = scene.backend.render(scene.request);
  for (int threads : { 2, 0, 1 })
  {
    scene.request.threads = threads;
    const sq::RenderResult other = scene.backend.render(scene.request);
    EXPECT_EQ(sqtest::largestDifference(one, other), 0.0) << threads << " threads";
    EXPECT_EQ(other.stats.samplesTotal, one.stats.samplesTotal);
    EXPECT_EQ(other.stats.queriesTotal, one.stats.queriesTotal);
    EXPECT_EQ(other.stats.walkedCells, one.stats.walkedCells);
  }
}

// Small meshes keep their cells set up between frames (EmbreeBackend::setUpCellsAhead): new
// scalars (the next time step) and new geometry must be rendered from their own, not from the
// last frame's: the image and counts of a backend that saw the earlier field and mesh first
// equal to the bit those of one given only the new ones (new mesh and scalars, new scalars, new
// points under the same scalars), on a mesh of every shape (both tables kept).
TEST(Traversal, KeptCellSetupsFollowNewScalarsAndGeometry)
{
  Scene kept, fresh;
  setUp(kept, sqtest::boxOfTetrahedra(3, glm::dvec3(0), glm::dvec3(1)), 0.25);
  kept.backend.render(kept.request);
  const sq::Mesh mesh = sqtest::mixedCells(3);
  const auto fieldOf = [&](double (*f)(const glm::dvec3&)) {
    auto field = std::make_shared<sq::ScalarField>();
    field->setValues(sq::ScalarCentering::Point, sqtest::pointField(mesh, f));
    field->rangeMin = -1.0;
    field->rangeMax = 2.0;
    return field;
  };
  const auto field = fieldOf([](const glm::dvec3& p) { return std::cos(2.0 * p.z) + p.x * p.y; });
  const auto otherField = fieldOf([](const glm::dvec3& p) { return p.x - std::sin(3.0 * p.y * p.z); });
  setUp(fresh, sq::Mesh(mesh), 0.25);
  const sq::TransferFunction tf =
    sq::TransferFunction::ramp(-1.0, 2.0, glm::vec3(0.1, 0.2, 0.9), glm::vec3(0.9, 0.3, 0.1), 0.05f, 0.9f);
  kept.backend.setGeometry(fresh.geometry);
  kept.request = fresh.request;
  for (Scene* scene : { &kept, &fresh })
  {
    scene->backend.setScalars(field);
    scene->backend.setTransferFunction(tf);
  }
  const auto sameFrame = [&](const char* what) {
    const sq::RenderResult a = kept.backend.render(kept.request), b = fresh.backend.render(fresh.request);
    EXPECT_GT(b.stats.samplesTotal, 1000u) << what; // the mesh seen, not missed
    EXPECT_EQ(sqtest::largestDifference(a, b), 0.0) << what;
    EXPECT_EQ(a.stats.samplesTotal, b.stats.samplesTotal) << what;
    EXPECT_EQ(a.stats.cellsSetUpBytes, mesh.cellCount() * (sizeof(sq::LinearTetrahedron) + sizeof(sq::AffineCell)))
      << what;
  };
  sameFrame("new mesh and scalars");
  kept.backend.setScalars(otherField);
  fresh.backend.setGeometry(fresh.geometry); // nothing kept from the first field
  fresh.backend.setScalars(otherField);
  sameFrame("new scalars");
  // The points move, the scalars stay (a deforming mesh).
  const auto moved = sq::MeshGeometry::build(sqtest::jitterPoints(mesh, 1.0 / 3.0, 0.2, 11));
  kept.backend.setGeometry(moved);
  fresh.backend.setGeometry(moved);
  fresh.backend.setScalars(otherField);
  sameFrame("new points");
}

// The first queries of a tile row traced as one Embree packet (RenderRequest::queryPackets)
// answer what each ray's own first query would: the same image and the same counts, for both
// methods that take them, sampled and exact, on a mesh whose rays start outside it and re-enter
// it (the U shape: the tie rule's second query follows a packet's entry face) and on one cracked
// between every other cell. Embree's packet and single-ray kernels are not the same code (which
// one runs depends on the CPU: with AVX2 and no AVX-512 a packet of 16 is split into 8-wide
// ones): a hit distance may differ in its last float bits, and a ray through an edge may be
// answered by either triangle there. Sampled frames do not see it (samples sit at fixed
// distances); exact integration takes a re-entry's distance from the hit, so its segments move
// by that rounding: 1.5e-7 to 2.1e-7 of a pixel seen with AVX2, bit for bit equal with AVX-512.
// A wrong cell or a lost segment costs a pixel a cell's contribution, 1e-3 and more here.
TEST(Traversal, FirstQueriesTracedAsPacketsChangeNothing)
{
  const sq::Mesh box = sqtest::boxOfTetrahedra(4, glm::dvec3(0), glm::dvec3(1));
  for (const sq::Mesh& mesh : { sqtest::uShape(3), sqtest::mixedCells(3),
         sqtest::detachCells(box, [](std::size_t c) { return c % 2 == 1; }) })
  {
    Scene scene;
    setUp(scene, mesh, 0.25);
    std::uint64_t tieRuleQueries = 0;
    for (sq::TraversalMethod method : { sq::TraversalMethod::Segment, sq::TraversalMethod::Hybrid })
    {
      for (sq::Integration integration : { sq::Integration::Sampled, sq::Integration::Exact })
      {
        scene.request.method = method;
        scene.request.integration = integration;
        scene.request.queryPackets = false;
        const sq::RenderResult single = scene.backend.render(scene.request);
        scene.request.queryPackets = true;
        const sq::RenderResult packets = scene.backend.render(scene.request);
        const std::string which =
          std::string(sq::traversalMethodName(method)) + ", " + sq::integrationName(integration);
        EXPECT_GT(single.stats.queriesTotal, 0u) << which;
        const bool exact = integration == sq::Integration::Exact;
        EXPECT_LE(sqtest::largestDifference(single, packets), exact ? 1e-6 : 0.0) << which;
        EXPECT_EQ(packets.stats.queriesTotal, single.stats.queriesTotal) << which;
        // An edge answered by the other triangle may be an entry face, which the tie rule asks
        // again (2 of 239 and 293 seen with AVX2): within 2%, where the query count is equal.
        EXPECT_NEAR(static_cast<double>(packets.stats.tieRuleQueries),
          static_cast<double>(single.stats.tieRuleQueries), 0.02 * single.stats.tieRuleQueries)
          << which;
        EXPECT_EQ(packets.stats.samplesTotal, single.stats.samplesTotal) << which;
        EXPECT_EQ(packets.stats.walkedCells, single.stats.walkedCells) << which;
        EXPECT_EQ(packets.stats.lostRays, 0u) << which;
        tieRuleQueries += packets.stats.tieRuleQueries;
      }
    }
    // Every mesh has rays whose first sample lies outside it, where a packet's plain hit is an
    // entry face and the tie rule asks again.
    EXPECT_GT(tieRuleQueries, 0u);
  }
}

// Cells that touch without sharing points (a crack): the exit face of one and the entry face
// of the other coincide, and a query from inside the first must not take the entry face and
// call the sample outside. The cracked box renders as the connected one, by both methods.
TEST(Traversal, CracksBetweenUnconnectedCellsAreNotHoles)
{
  for (int shape = 0; shape < 2; ++shape)
  {
    const sq::Mesh connected = shape == 0
      ? sqtest::boxOfHexahedra(4, glm::dvec3(0), glm::dvec3(1))
      : sqtest::boxOfTetrahedra(4, glm::dvec3(0), glm::dvec3(1));
    // Detach every other cell: cracks everywhere, in all three axis directions.
    const sq::Mesh cracked = sqtest::detachCells(connected, [](std::size_t c) { return c % 2 == 1; });
    for (sq::TraversalMethod method :
      { sq::TraversalMethod::Segment, sq::TraversalMethod::Point, sq::TraversalMethod::Hybrid })
    {
      Scene reference, scene;
      setUp(reference, connected, 0.25);
      setUp(scene, cracked, 0.25);
      reference.request.method = scene.request.method = method;
      const sq::RenderResult a = reference.backend.render(reference.request);
      const sq::RenderResult b = scene.backend.render(scene.request);
      // The same tolerance as SegmentPointAndHybridGiveTheSameImage: only samples right at the
      // coincident faces may go to the other cell, with the same (continuous) value.
      EXPECT_LT(sqtest::largestDifference(a, b), 1e-4) << "shape " << shape << " method " << int(method);
      EXPECT_EQ(a.stats.samplesTotal, b.stats.samplesTotal) << "shape " << shape;
      EXPECT_EQ(b.stats.lostRays, 0u);
    }
  }
}

// The U shape's notch: rays that leave the mesh and come back in see both arms. A ray through
// both arms at the notch's height crosses 2 units of mesh; its opacity must match that.
TEST(Traversal, RaysReEnterNonConvexMeshes)
{
  sq::Mesh mesh = sqtest::uShape(2);
  auto field = std::make_shared<sq::ScalarField>();
  field->setValues(sq::ScalarCentering::Point, std::vector<float>(mesh.pointCount(), 1.0f));
  const glm::dvec3 origin = mesh.origin;
  auto geometry = sq::MeshGeometry::build(std::move(mesh));
  sq::EmbreeBackend backend;
  backend.setGeometry(geometry);
  backend.setScalars(field);
  const double tau = 1.0;
  sq::TransferFunction tf = sq::TransferFunction::ramp(0, 1, glm::vec3(1), glm::vec3(1), 1.0f, 1.0f);
  tf.unitDistance = 1.0 / tau;
  backend.setTransferFunction(tf);
  std::uint64_t segmentQueries = 0;
  for (const sq::TraversalMethod method :
    { sq::TraversalMethod::Segment, sq::TraversalMethod::Point, sq::TraversalMethod::Hybrid })
  {
    sq::RenderRequest request;
    // Look along +x through y = 2.1 (the notch spans 1 < x < 2 there), z = 0.3: off the
    // cells' face planes (rays lying in face planes are a case of their own).
    const glm::dvec3 eye = glm::dvec3(-1.0, 2.1, 0.3) - origin;
    request.camera = sq::Camera::lookAt(eye, eye + glm::dvec3(1, 0, 0), glm::dvec3(0, 0, 1), 0.0, 0.02,
      0.5, 10.0, 1, 1);
    request.method = method;
    request.step = 1.0 / 256.0;
    request.earlyTerminationOpacity = 1.0f;
    const sq::RenderResult result = backend.render(request);
    // Sampled length within one step per arm of the exact 2 (see the constant-block test).
    EXPECT_NEAR(result.rgba[0].a, 1.0 - std::exp(-2.0 * tau), 2.0 * tau * request.step);
    if (method != sq::TraversalMethod::Point)
    {
      EXPECT_EQ(result.stats.cellsCrossed, 4u); // 2 cells per arm
      EXPECT_EQ(result.stats.lostRays, 0u);
    }
    if (method == sq::TraversalMethod::Segment)
    {
      segmentQueries = result.stats.queriesTotal;
    }
    if (method == sq::TraversalMethod::Hybrid)
    {
      // Each arm's second cell is walked into, and the second arm's first cell too, from the
      // face where the query made in the notch found the ray re-entering (enterAfterQuery); a
      // boundary face is never walked through (the ray leaves each arm by a query). Each walk
      // saves segment query's query there.
      EXPECT_EQ(result.stats.walkedCells, 3u);
      EXPECT_LE(result.stats.queriesTotal + result.stats.walkedCells, segmentQueries);
    }
  }
}

// A ray from outside the mesh that enters it exactly where a boundary face (the upper
// hexahedron's side x = 1) meets the face between two cells (z = 1): the query from the first
// sample, far outside, finds both faces at one distance, and the tie rule (an exit face wins
// unless an entry face is closer by more than the face tolerance) names the upper cell, which
// the ray only touches at the edge. The upper cell is star-shaped, not convex (a lifted corner
// warps three of its faces), so its planes cannot check the claim; its vertices' box can
// (claimHolds). The ray then crosses only the lower cell: opacity 1 - exp(-L) for its chord L
// there, within one step per cell boundary crossed (the constant-block test's bound), on every
// backend and method; before claimHolds the samples outside the mesh, back to where the ray enters
// the box, counted as the upper cell's (L 1.12 -> 2.57).
TEST(Traversal, AnEdgeRayFromOutsideDoesNotClaimACellItOnlyTouches)
{
  sq::Mesh mesh;
  std::vector<glm::dvec3> points;
  for (const double z : { 0.0, 1.0, 2.0 })
    for (const glm::dvec2 xy : { glm::dvec2(0, 0), glm::dvec2(1, 0), glm::dvec2(1, 1), glm::dvec2(0, 1) })
      points.emplace_back(xy, z);
  points[8].z = 1.7; // the lowered corner of the upper cell (its top face folds inwards)
  // A third cell off the ray's path widens the bounding box, so that the ray's samples start
  // 1.45 before the edge.
  for (const double z : { 0.0, 0.5 })
    for (const glm::dvec2 xy : { glm::dvec2(1.2, 0), glm::dvec2(3, 0), glm::dvec2(3, 1), glm::dvec2(1.2, 1) })
      points.emplace_back(xy, z);
  mesh.setWorldPoints(points);
  const std::int32_t lower[8] = { 0, 1, 2, 3, 4, 5, 6, 7 }, upper[8] = { 4, 5, 6, 7, 8, 9, 10, 11 },
                     aside[8] = { 12, 13, 14, 15, 16, 17, 18, 19 };
  for (const std::int32_t* ids : { lower, upper, aside })
    mesh.addCell(sq::CellShape::Hexahedron, ids);
  const glm::dvec3 origin = mesh.origin;
  auto field = std::make_shared<sq::ScalarField>();
  field->setValues(sq::ScalarCentering::Point, std::vector<float>(mesh.pointCount(), 1.0f));
  auto geometry = sq::MeshGeometry::build(std::move(mesh));
  ASSERT_EQ(geometry->faces.cellForm[1], sq::FaceSet::CellStarShaped);
  // Through x = 1 at z = 1 + 1e-6, y = 0.5: the two faces' crossings 1.1e-6 apart along the ray,
  // within the face tolerance (1e-6 of the diagonal, 3.9e-6).
  const glm::dvec3 direction = -glm::normalize(glm::dvec3(1, 0, 2));
  const glm::dvec3 edge = glm::dvec3(1, 0.5, 1 + 1e-6) - origin;
  const glm::dvec3 eye = edge - 2.0 * direction;
  const double chord = 0.5 * std::sqrt(5.0); // from the edge down to z = 0, inside the lower cell
  sq::TransferFunction tf = sq::TransferFunction::ramp(0, 1, glm::vec3(1), glm::vec3(1), 1.0f, 1.0f);
  tf.unitDistance = 1.0;
  for (const sq::BackendKind kind : sqtest::backendsHere())
  {
    std::unique_ptr<sq::Backend> backend = sq::createBackend(kind);
    backend->setGeometry(geometry);
    backend->setScalars(field);
    backend->setTransferFunction(tf);
    for (const sq::TraversalMethod method :
      { sq::TraversalMethod::Segment, sq::TraversalMethod::Point, sq::TraversalMethod::Hybrid })
    {
      sq::RenderRequest request;
      request.camera = sq::Camera::lookAt(eye, eye + direction, glm::dvec3(0, 1, 0), 0.0, 0.02, 0.1, 10.0, 1, 1);
      request.method = method;
      request.step = 1.0 / 256.0;
      request.earlyTerminationOpacity = 1.0f;
      const sq::RenderResult result = backend->render(request);
      EXPECT_NEAR(result.rgba[0].a, 1.0 - std::exp(-chord), 2.0 * request.step)
        << sq::backendKindName(kind) << ", " << sq::traversalMethodName(method);
    }
  }
}

// The same request rendered with segment query and with the hybrid method.
std::pair<sq::RenderResult, sq::RenderResult> segmentAndHybrid(sq::Backend& backend, sq::RenderRequest request)
{
  request.method = sq::TraversalMethod::Segment;
  sq::RenderResult segment = backend.render(request);
  request.method = sq::TraversalMethod::Hybrid;
  return { std::move(segment), backend.render(request) };
}

// Rays through vertices and edges of a lattice of tetrahedra: at each, every face around the
// vertex or edge is the exit to within the face tolerance, so no exit there is clear. The hybrid
// walk goes on through the nearest face and checks that the cell it reaches holds the next
// sample (walkToSample's guess): a convex box of tetrahedra is then crossed with at most two
// queries, the first sample's and one where the ray runs exactly through the lattice point and
// no guess reaches a cell holding the next sample (it leaves through a face of the convex hull,
// with no query after it: leftForGood; without the guess each vertex or edge cost one more), and
// each ray takes the samples segment query takes, of the opacity of the
// chord through the box (a constant field: 1 - exp(-chord), to the samples' spacing, 2 steps as
// in the test above).
TEST(Traversal, HybridWalksPastVerticesAndEdgesWithoutQueries)
{
  sq::Mesh mesh = sqtest::boxOfTetrahedra(4, glm::dvec3(0), glm::dvec3(1));
  const glm::dvec3 origin = mesh.origin;
  auto field = std::make_shared<sq::ScalarField>();
  field->setValues(sq::ScalarCentering::Point, std::vector<float>(mesh.pointCount(), 1.0f));
  auto geometry = sq::MeshGeometry::build(std::move(mesh));
  sq::TransferFunction tf = sq::TransferFunction::ramp(0, 1, glm::vec3(1), glm::vec3(1), 1.0f, 1.0f);
  tf.unitDistance = 1.0;
  const glm::dvec3 direction = glm::normalize(glm::dvec3(1.0, 0.31, 0.17));
  // Lattice points the rays pass through: interior vertices, and midpoints of interior edges
  // along x, along a face diagonal and along the cube's diagonal (Kuhn's split shares 0-6).
  std::vector<glm::dvec3> through;
  for (const glm::dvec3 offset : { glm::dvec3(0), glm::dvec3(0.5, 0, 0), glm::dvec3(0.5, 0.5, 0), glm::dvec3(0.5) })
    for (const glm::dvec3 vertex : { glm::dvec3(1, 1, 1), glm::dvec3(2, 1, 2), glm::dvec3(1, 2, 2) })
      through.push_back((vertex + offset) / 4.0);
  for (const sq::BackendKind kind : sqtest::backendsHere())
  {
    std::unique_ptr<sq::Backend> backend = sq::createBackend(kind);
    backend->setGeometry(geometry);
    backend->setScalars(field);
    backend->setTransferFunction(tf);
    for (const glm::dvec3& point : through)
    {
      const glm::dvec3 eye = point - 3.0 * direction; // outside the unit box
      // The chord: where the line leaves the last of the box's slabs minus where it enters the last.
      const glm::dvec3 near = (glm::dvec3(0) - eye) / direction, far = (glm::dvec3(1) - eye) / direction;
      const glm::dvec3 enter = glm::min(near, far), leave = glm::max(near, far);
      const double chord = glm::min(leave.x, glm::min(leave.y, leave.z)) - glm::max(enter.x, glm::max(enter.y, enter.z));
      sq::RenderRequest request;
      request.camera = sq::Camera::lookAt(eye - origin, eye - origin + direction, glm::dvec3(0, 0, 1), 0.0, 0.02,
        0.1, 10.0, 1, 1);
      request.step = 1.0 / 256.0;
      request.earlyTerminationOpacity = 1.0f;
      const auto [segment, hybrid] = segmentAndHybrid(*backend, request);
      const std::string where = std::string(sq::backendKindName(kind)) + " through " + std::to_string(point.x) + ", " +
        std::to_string(point.y) + ", " + std::to_string(point.z);
      EXPECT_NEAR(hybrid.rgba[0].a, 1.0 - std::exp(-chord), 2.0 * request.step) << where;
      EXPECT_NEAR(hybrid.rgba[0].a, segment.rgba[0].a, 1e-5) << where; // the same samples, float sums
      EXPECT_EQ(hybrid.stats.samplesTotal, segment.stats.samplesTotal) << where;
      EXPECT_LE(hybrid.stats.queriesTotal, 2u) << where;
      EXPECT_EQ(hybrid.stats.lostRays, 0u) << where;
    }
  }
}

// A ray that leaves a convex mesh short of the box it is clipped to (a box of tetrahedra turned
// about an axis: its own bounding box is larger) needs no query after it: it left through a face
// of the convex hull (leftForGood). The hybrid method then makes each ray's first query alone.
// Where a ray leaves through a face off the hull (the U shape's notch, looked through along x),
// the query after it finds where the ray comes back. Both take the samples segment query takes,
// of its opacity (float sums in another order: 1e-5).
TEST(Traversal, HybridMakesNoQueryAfterLeavingThroughTheHull)
{
  const sq::Mesh box = sqtest::boxOfTetrahedra(3, glm::dvec3(0.0), glm::dvec3(1.0));
  const glm::dmat3 turn = glm::dmat3(glm::rotate(glm::dmat4(1.0), 0.6, glm::normalize(glm::dvec3(1.0, 2.0, 3.0))));
  std::vector<glm::dvec3> turned;
  for (const glm::dvec3& p : box.points)
    turned.push_back(turn * (p + box.origin - glm::dvec3(0.5)));
  sq::Mesh turnedBox = box;
  turnedBox.setWorldPoints(turned);
  struct Case
  {
    const char* name;
    sq::Mesh mesh;
    glm::dvec3 eye, target; // world coordinates
    bool convex;
  };
  Case cases[] = {
    { "turned box", std::move(turnedBox), glm::dvec3(0.3, -2.5, 0.4), glm::dvec3(0.0), true },
    { "U shape through its notch", sqtest::uShape(3), glm::dvec3(-2.0, 2.0, 0.5), glm::dvec3(3.0, 2.0, 0.5), false },
  };
  sq::TransferFunction tf = sq::TransferFunction::ramp(0, 1, glm::vec3(1), glm::vec3(1), 1.0f, 1.0f);
  tf.unitDistance = 1.0;
  for (Case& c : cases)
  {
    auto field = std::make_shared<sq::ScalarField>();
    field->setValues(sq::ScalarCentering::Point, std::vector<float>(c.mesh.pointCount(), 1.0f));
    const glm::dvec3 origin = c.mesh.origin;
    auto geometry = sq::MeshGeometry::build(std::move(c.mesh));
    for (const sq::BackendKind kind : sqtest::backendsHere())
    {
      const std::string where = std::string(c.name) + ", " + sq::backendKindName(kind);
      std::unique_ptr<sq::Backend> backend = sq::createBackend(kind);
      backend->setGeometry(geometry);
      backend->setScalars(field);
      backend->setTransferFunction(tf);
      sq::RenderRequest request;
      request.camera =
        sq::Camera::lookAt(c.eye - origin, c.target - origin, glm::dvec3(0, 0, 1), 10.0, 0.0, 0.1, 10.0, 8, 8);
      request.step = 1.0 / 64.0;
      request.earlyTerminationOpacity = 1.0f;
      const auto [segment, hybrid] = segmentAndHybrid(*backend, request);
      ASSERT_GT(hybrid.stats.rays, 0u) << where;
      EXPECT_EQ(hybrid.stats.samplesTotal, segment.stats.samplesTotal) << where;
      for (std::size_t i = 0; i < hybrid.rgba.size(); ++i)
        EXPECT_NEAR(hybrid.rgba[i].a, segment.rgba[i].a, 1e-5) << where << ", pixel " << i;
      if (c.convex)
        EXPECT_EQ(hybrid.stats.queriesTotal, hybrid.stats.rays) << where;
      else
        EXPECT_GE(hybrid.stats.queriesTotal, 2 * hybrid.stats.rays) << where; // in, and back in after the notch
    }
  }
}

TEST(Traversal, CameraInsideTheMesh)
{
  sq::Mesh mesh = sqtest::boxOfTetrahedra(4, glm::dvec3(0), glm::dvec3(1));
  auto field = std::make_shared<sq::ScalarField>();
  field->setValues(sq::ScalarCentering::Point, std::vector<float>(mesh.pointCount(), 1.0f));
  const glm::dvec3 origin = mesh.origin;
  auto geometry = sq::MeshGeometry::build(std::move(mesh));
  sq::EmbreeBackend backend;
  backend.setGeometry(geometry);
  backend.setScalars(field);
  sq::TransferFunction tf = sq::TransferFunction::ramp(0, 1, glm::vec3(1), glm::vec3(1), 1.0f, 1.0f);
  backend.setTransferFunction(tf);
  sq::RenderRequest request;
  // Eye at the box centre looking at +x with a tiny near plane: every ray starts inside a cell
  // and runs to the face x = 1 at distance 0.5 / cos(angle to the axis).
  const glm::dvec3 eye = glm::dvec3(0.5, 0.5, 0.5) - origin;
  request.camera = sq::Camera::lookAt(eye, eye + glm::dvec3(1, 0, 0), glm::dvec3(0, 0, 1), 40.0, 0.0,
    1e-3, 10.0, 16, 16);
  request.step = 1.0 / 256.0;
  request.earlyTerminationOpacity = 1.0f;
  for (const sq::TraversalMethod method :
    { sq::TraversalMethod::Segment, sq::TraversalMethod::Point, sq::TraversalMethod::Hybrid })
  {
    request.method = method;
    const sq::RenderResult result = backend.render(request);
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 16; ++x)
      {
        const sq::Ray ray = request.camera.pixelRay(x, y);
        // Path from the ray origin (on the near plane) to the plane x = 1 - origin.x.
        const double length = ((1.0 - origin.x) - ray.origin.x) / ray.direction.x;
        EXPECT_NEAR(result.rgba[y * 16 + x].a, 1.0 - std::exp(-length), request.step);
      }
    EXPECT_EQ(result.stats.lostRays, 0u);
  }
}

// The frame traces only the pixels of Camera::pixelsCovering: every pixel whose ray meets the box
// must lie in it, and where the box is in front of the eye the rectangle must bound it (not the
// whole image), else nothing would be saved.
TEST(Traversal, OnlyPixelsWhoseRaysMissTheBoxAreLeftUntraced)
{
  const glm::dvec3 lower(-0.3, 0.1, -0.2), upper(0.9, 0.7, 0.4);
  const glm::dvec3 up(0, 0, 1);
  struct View
  {
    sq::Camera camera;
    bool bounded; // whether the rectangle must be smaller than the image
  };
  const int w = 96, h = 64;
  const View views[] = {
    // Perspective from outside, the box off the image's centre and cut by its right edge.
    { sq::Camera::lookAt(glm::dvec3(-3, -2, 1), glm::dvec3(1.3, 0.4, 0.1), up, 30.0, 0.0, 0.1, 20.0, w, h), true },
    // Parallel, looking along an axis and along a diagonal.
    { sq::Camera::lookAt(glm::dvec3(0.3, -5, 0.1), glm::dvec3(0.3, 0.4, 0.1), up, 0.0, 3.0, 0.1, 20.0, w, h), true },
    { sq::Camera::lookAt(glm::dvec3(4, 4, 3), glm::dvec3(0.3, 0.4, 0.1), up, 0.0, 2.0, 0.1, 20.0, w, h), true },
    // Close by with a wide angle: the box's corners project far apart.
    { sq::Camera::lookAt(glm::dvec3(0.3, -0.4, 0.1), glm::dvec3(0.3, 0.4, 0.1), up, 120.0, 0.0, 0.01, 20.0, w, h), false },
    // Inside the box, and with the box behind the eye: no bound from the corners.
    { sq::Camera::lookAt(glm::dvec3(0.3, 0.4, 0.1), glm::dvec3(2, 0.4, 0.1), up, 60.0, 0.0, 0.01, 20.0, w, h), false },
    { sq::Camera::lookAt(glm::dvec3(2, 0.4, 0.1), glm::dvec3(4, 0.4, 0.1), up, 60.0, 0.0, 0.01, 20.0, w, h), false },
  };
  for (const View& view : views)
  {
    const sq::PixelRect rect = view.camera.pixelsCovering(lower, upper);
    int meeting = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
      {
        const sq::Ray ray = view.camera.pixelRay(x, y);
        double tEnter = 0.0, tExit = 0.0;
        if (!sq::shared::clipToBox(ray.origin, ray.direction, lower, upper, tEnter, tExit))
          continue;
        ++meeting;
        EXPECT_TRUE(x >= rect.x0 && x < rect.x1 && y >= rect.y0 && y < rect.y1)
          << "pixel " << x << ", " << y << " meets the box outside " << rect.x0 << ".." << rect.x1 << " x "
          << rect.y0 << ".." << rect.y1;
      }
    if (view.bounded)
    {
      EXPECT_GT(meeting, 0);
      EXPECT_LT((rect.x1 - rect.x0) * (rect.y1 - rect.y0), w * h);
    }
  }
}

// The Embree backend's rays come a row at a time (Camera::rowRays, the near and far points
// stepped along the row); they must be pixelRay's rays to rounding, under perspective, parallel
// and off-axis projections (an asymmetric frustum, as VTK's window centre makes), the camera
// inside the scene included, from any pixel of a row on. Tolerance: stepping adds a rounding
// of the step per pixel, some 1e-16 of the view's size times 96 pixels; 1e-12 is well above
// that and far below a face tolerance (1e-6 of a mesh's diagonal).
TEST(Traversal, RowRaysArePixelRaysToRounding)
{
  const glm::dvec3 up(0, 0, 1);
  const int w = 96, h = 40;
  const glm::dmat4 view = glm::lookAt(glm::dvec3(-3, -2, 1), glm::dvec3(1.3, 0.4, 0.1), up);
  const sq::Camera cameras[] = {
    sq::Camera::lookAt(glm::dvec3(-3, -2, 1), glm::dvec3(1.3, 0.4, 0.1), up, 30.0, 0.0, 0.1, 20.0, w, h),
    sq::Camera::lookAt(glm::dvec3(4, 4, 3), glm::dvec3(0.3, 0.4, 0.1), up, 0.0, 2.0, 0.1, 20.0, w, h),
    sq::Camera::lookAt(glm::dvec3(0.3, 0.4, 0.1), glm::dvec3(2, 0.4, 0.1), up, 120.0, 0.0, 0.01, 20.0, w, h),
    sq::Camera::fromLocalToNdc(glm::frustum(-0.02, 0.07, -0.01, 0.03, 0.1, 20.0) * view, w, h),
  };
  for (const sq::Camera& camera : cameras)
    for (int y = 0; y < h; y += 13)
      for (int x0 : { 0, 37 })
      {
        sq::Ray rays[64];
        const int count = std::min(64, w - x0);
        camera.rowRays(x0, y, count, rays);
        for (int i = 0; i < count; ++i)
        {
          const sq::Ray expected = camera.pixelRay(x0 + i, y);
          const double scale = expected.farDistance;
          EXPECT_LT(glm::length(rays[i].origin - expected.origin), 1e-12 * scale) << "pixel " << x0 + i << ", " << y;
          EXPECT_LT(glm::length(rays[i].direction - expected.direction), 1e-12) << "pixel " << x0 + i << ", " << y;
          EXPECT_NEAR(rays[i].farDistance, expected.farDistance, 1e-12 * scale) << "pixel " << x0 + i << ", " << y;
          EXPECT_EQ(rays[i].nearDistance, 0.0);
        }
      }
}

TEST(Backend, RejectsUnusableRequestsWithAMessage)
{
  Scene scene;
  setUp(scene, sqtest::boxOfHexahedra(2, glm::dvec3(0), glm::dvec3(1)), 0.5);
  sq::RenderRequest bad = scene.request;
  bad.step = 0.0;
  EXPECT_THROW(scene.backend.render(bad), std::invalid_argument);
  bad = scene.request;
  bad.camera.width = 0;
  EXPECT_THROW(scene.backend.render(bad), std::invalid_argument);
  bad = scene.request;
  bad.step = 1e-12;
  try
  {
    scene.backend.render(bad);
    ADD_FAILURE() << "a step of 1e-12 on a unit box was accepted";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("too small"), std::string::npos) << e.what();
  }
}

} // namespace
