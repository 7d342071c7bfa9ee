#include "EmbreeBackend.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

#include "Parallel.h"
#include "RayTraversal.h"
#include "SqRayBox.h"

namespace sq
{

namespace
{

// Embree reports build and allocation errors through this callback; keep the last one so the
// failing call can throw with it.
void recordEmbreeError(void* userPtr, RTCError code, const char* message)
{
  auto* last = static_cast<std::string*>(userPtr);
  *last = std::string("Embree error ") + std::to_string(static_cast<int>(code)) + ": " +
    (message ? message : "");
}

bool trackEmbreeMemory(void* userPtr, ssize_t bytes, bool /*post*/)
{
  static_cast<std::atomic<std::ptrdiff_t>*>(userPtr)->fetch_add(bytes);
  return true;
}

// The query of both traversal methods: the closest face hit along a ray, with one rule for
// ties (the Vulkan shaders apply the same rule). Where two unconnected cells touch (a crack of
// duplicated points, a non-conforming interface), the exit face of the cell holding the query
// point and the entry face of its neighbour coincide; the nearest of the two is a matter of float
// rounding, and taking the entry face would call a point inside a cell "outside the mesh". So an
// exit face (a cell before it) wins over an entry face (none before it) that is not closer by
// more than `tieTolerance`. The plain closest hit comes first; where it is an entry face, a
// second query whose filter passes entry faces over finds the nearest exit face, at most the
// tolerance beyond it, and the two are compared (the nearest entry face is the plain hit itself).

void passOverEntryFaces(const RTCFilterFunctionNArguments* args);

struct ClosestHitContext
{
  RTCIntersectContext embree; // first member: Embree hands the filter a pointer to it
  const MeshGeometry* geometry = nullptr;

  /// A query of `geometry`'s faces; with `exitFacesOnly`, entry faces are passed over (the tie
  /// rule's second query). `coherent`: a packet of neighbouring rays.
  ClosestHitContext(const MeshGeometry* faces, bool exitFacesOnly, bool coherent)
    : geometry(faces)
  {
    rtcInitIntersectContext(&embree);
    embree.flags = coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    embree.filter = exitFacesOnly ? passOverEntryFaces : nullptr;
  }
};

void passOverEntryFaces(const RTCFilterFunctionNArguments* args)
{
  auto* context = reinterpret_cast<ClosestHitContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i)
  {
    if (!args->valid[i])
    {
      continue;
    }
    const std::uint32_t triangle = RTCHitN_primID(args->hit, args->N, i);
    const glm::vec3 direction(RTCRayN_dir_x(args->ray, args->N, i), RTCRayN_dir_y(args->ray, args->N, i),
      RTCRayN_dir_z(args->ray, args->N, i));
    if (traversal::crossing(traversal::MeshScene{ *context->geometry }, triangle, direction).x < 0)
    {
      args->valid[i] = 0; // an entry face; an exit face Embree keeps as the closest hit so far
    }
  }
}

struct EmbreeClosestHit
{
  RTCScene scene;
  const MeshGeometry* geometry;
  float tieTolerance;
  /// Counted where given (outside the mesh, cracks): each worker of a frame counts into its own
  /// (a count shared by the workers was a cache line passed between cores at every count).
  std::uint64_t* tieRuleQueries = nullptr;

  QueryHit operator()(const glm::dvec3& origin, const glm::vec3& direction) const
  {
    // First the plain closest hit. From inside a cell it is normally that cell's exit face,
    // and the query is done; only an entry face (an answer "outside the mesh") is checked
    // again with the filter that passes entry faces over, so the tie rule costs a second query
    // only where the ray is outside the mesh or at a crack. That query reaches only the tie
    // tolerance beyond the entry face: the entry face is the closest face, so an exit face
    // farther than that loses to it anyway.
    const QueryHit plain = trace(origin, direction, false, 0.0f, std::numeric_limits<float>::infinity());
    if (!needsTieRule(plain, glm::vec3(origin), direction))
    {
      return plain;
    }
    const glm::vec2 range = traversal::tieRuleRange(plain, tieTolerance); // Shaders/SqSegments.h
    const QueryHit exit = trace(origin, direction, true, range.x, range.y);
    return traversal::tieRuleAnswer(plain, exit, tieTolerance); // Shaders/SqSegments.h
  }

  /// The plain hit is checked again with the tie rule (Shaders/SqSegments.h): counted.
  bool needsTieRule(const QueryHit& plain, const glm::vec3& origin, const glm::vec3& direction) const
  {
    if (!traversal::needsTieRule(traversal::MeshScene{ *geometry }, plain, origin, direction))
    {
      return false;
    }
    if (tieRuleQueries)
    {
      ++*tieRuleQueries;
    }
    return true;
  }

  /// The closest hit between `from` and `reach`; with `exitFacesOnly`, the closest exit face.
  QueryHit trace(const glm::dvec3& origin, const glm::vec3& direction, bool exitFacesOnly, float from, float reach) const
  {
    ClosestHitContext context(geometry, exitFacesOnly, false);
    RTCRayHit rayHit;
    rayHit.ray.org_x = static_cast<float>(origin.x);
    rayHit.ray.org_y = static_cast<float>(origin.y);
    rayHit.ray.org_z = static_cast<float>(origin.z);
    rayHit.ray.dir_x = direction.x;
    rayHit.ray.dir_y = direction.y;
    rayHit.ray.dir_z = direction.z;
    rayHit.ray.tnear = from;
    rayHit.ray.tfar = reach;
    rayHit.ray.time = 0.0f;
    rayHit.ray.mask = 0xFFFFFFFFu;
    rayHit.ray.id = 0;
    rayHit.ray.flags = 0;
    rayHit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rayHit.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rayHit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene, &context.embree, &rayHit);
    QueryHit hit;
    hit.hit = rayHit.hit.geomID != RTC_INVALID_GEOMETRY_ID;
    hit.distance = rayHit.ray.tfar;
    hit.triangle = rayHit.hit.primID;
    return hit;
  }
};

/// The first query of a ray, traced ahead of its traversal in a packet with its neighbours'.
struct FirstQuery
{
  glm::vec3 origin{ 0.0f }; ///< as the query sends it, in float
  glm::vec3 direction{ 0.0f };
  QueryHit answer; ///< the closest hit, the tie rule applied
  bool traced = false; ///< set by tracePackets, cleared once the traversal has used it
};

/// Rays of neighbouring pixels start their traversals side by side, so their first queries
/// are coherent: traced as one packet (rtcIntersect8 or rtcIntersect16 with Embree's coherent
/// flag), they share the walk down the BVH. Later queries (re-entries, cracks, cells that
/// cannot be walked) are scattered along the rays and stay single (Bench/RESULTS.md has both).
template <int Width>
struct PacketOf;
template <>
struct PacketOf<8>
{
  using RayHit = RTCRayHit8;
  static void intersect(const int* valid, RTCScene scene, RTCIntersectContext* context, RayHit* rayHit)
  {
    rtcIntersect8(valid, scene, context, rayHit);
  }
};
template <>
struct PacketOf<16>
{
  using RayHit = RTCRayHit16;
  static void intersect(const int* valid, RTCScene scene, RTCIntersectContext* context, RayHit* rayHit)
  {
    rtcIntersect16(valid, scene, context, rayHit);
  }
};

/// One packet of the rays wanted[i] of queries[0 .. count), each from from[i] to reach[i]; with
/// `exitFacesOnly`, entry faces are passed over (the tie rule's second query). The hits go into
/// hits[i].
template <int Width>
void tracePacket(RTCScene scene, const MeshGeometry& geometry, const FirstQuery* queries, const bool* wanted,
  const float* from, const float* reach, bool exitFacesOnly, QueryHit* hits, int count)
{
  alignas(64) typename PacketOf<Width>::RayHit packet;
  alignas(64) int valid[Width];
  for (int i = 0; i < Width; ++i)
  {
    const bool on = i < count && wanted[i];
    valid[i] = on ? -1 : 0;
    const glm::vec3 o = on ? queries[i].origin : glm::vec3(0.0f);
    const glm::vec3 d = on ? queries[i].direction : glm::vec3(0.0f, 0.0f, 1.0f);
    packet.ray.org_x[i] = o.x;
    packet.ray.org_y[i] = o.y;
    packet.ray.org_z[i] = o.z;
    packet.ray.dir_x[i] = d.x;
    packet.ray.dir_y[i] = d.y;
    packet.ray.dir_z[i] = d.z;
    packet.ray.tnear[i] = on ? from[i] : 0.0f;
    packet.ray.tfar[i] = on ? reach[i] : 0.0f;
    packet.ray.time[i] = 0.0f;
    packet.ray.mask[i] = 0xFFFFFFFFu;
    packet.ray.id[i] = static_cast<unsigned>(i);
    packet.ray.flags[i] = 0;
    packet.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    packet.hit.primID[i] = RTC_INVALID_GEOMETRY_ID;
    packet.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
  ClosestHitContext context(&geometry, exitFacesOnly, true);
  PacketOf<Width>::intersect(valid, scene, &context.embree, &packet);
  for (int i = 0; i < count; ++i)
  {
    hits[i].hit = packet.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
    hits[i].distance = packet.ray.tfar[i];
    hits[i].triangle = packet.hit.primID[i];
  }
}

/// The answers to queries[0 .. count) whose `traced` the caller set (true: wanted): the plain
/// closest hits as one packet, then, for those that hit an entry face, the tie rule's second
/// query as another (EmbreeClosestHit does the same one ray at a time).
template <int Width>
void tracePackets(const EmbreeClosestHit& query, FirstQuery* queries, int count)
{
  bool wanted[Width] = {};
  float from[Width] = {};
  float reach[Width] = {};
  QueryHit plain[Width], exit[Width];
  bool anyTie = false;
  for (int i = 0; i < count; ++i)
  {
    wanted[i] = queries[i].traced;
    reach[i] = std::numeric_limits<float>::infinity();
  }
  tracePacket<Width>(query.scene, *query.geometry, queries, wanted, from, reach, false, plain, count);
  for (int i = 0; i < count; ++i)
  {
    wanted[i] = wanted[i] && query.needsTieRule(plain[i], queries[i].origin, queries[i].direction);
    const glm::vec2 range = traversal::tieRuleRange(plain[i], query.tieTolerance);
    from[i] = range.x;
    reach[i] = range.y;
    anyTie = anyTie || wanted[i];
  }
  if (anyTie)
  {
    tracePacket<Width>(query.scene, *query.geometry, queries, wanted, from, reach, true, exit, count);
  }
  for (int i = 0; i < count; ++i)
  {
    queries[i].answer = wanted[i] ? traversal::tieRuleAnswer(plain[i], exit[i], query.tieTolerance) : plain[i];
  }
}

/// The query a ray's traversal sees: its first query answered from the packets where it asks
/// from the point and along the direction that were traced ahead (always, but for rounding:
/// then, and for every later query, the query itself).
struct QueryWithFirstAnswered
{
  const EmbreeClosestHit& query;
  FirstQuery& first;

  QueryHit operator()(const glm::dvec3& origin, const glm::vec3& direction) const
  {
    const bool answered = first.traced && glm::vec3(origin) == first.origin && direction == first.direction;
    first.traced = false;
    return answered ? first.answer : query(origin, direction);
  }
};

/// One row of a tile: its rays, how far each may go (the far plane, or opaque geometry), and
/// their first queries.
struct TileRow
{
  static constexpr int Size = 16; ///< the tile's width: one packet of 16, or two of 8
  Ray rays[Size];
  double maxDistances[Size];
  FirstQuery first[Size];
};

/// The rays of pixels x0 .. x0 + count - 1 of image row y, none of them traced ahead yet; with
/// jittering, each ray's origin moved back by its pixel's fraction of the step
/// (traversal::sampleJitter), its distances measured from there (Traversal.glsl's tracePixel does
/// the same).
void setUpRow(const RenderRequest& request, int x0, int y, int count, TileRow& row)
{
  const int width = request.camera.width;
  const bool jitter = request.jittersSamples();
  request.camera.rowRays(x0, y, count, row.rays);
  for (int i = 0; i < count; ++i)
  {
    const int x = x0 + i;
    Ray& ray = row.rays[i];
    row.maxDistances[i] = ray.farDistance;
    if (!request.depthNdc.empty())
    {
      row.maxDistances[i] = std::min(row.maxDistances[i],
        request.camera.distanceAtDepth(ray, x, y, request.depthNdc[static_cast<std::size_t>(y) * width + x]));
    }
    if (jitter)
    {
      const double back = traversal::sampleJitter(std::uint32_t(x), std::uint32_t(y)) * request.step;
      ray.origin -= back * ray.direction;
      ray.nearDistance = back;
      ray.farDistance += back;
      row.maxDistances[i] += back;
    }
    row.first[i].traced = false;
  }
}

/// The first queries of the row's rays (where firstQueryDistance knows them), traced as packets
/// of `packetWidth` (16 or 8).
template <TraversalMethod Method, Sampling Mode, Integration Integrate>
void traceFirstQueries(const TraversalContext& context, const EmbreeClosestHit& query, int packetWidth, int count, TileRow& row)
{
  for (int i = 0; i < count; ++i)
  {
    double t = 0.0;
    if (firstQueryDistance<Method, Mode, Integrate>(context, row.rays[i], row.maxDistances[i], t))
    {
      const Ray& ray = row.rays[i];
      row.first[i] = { glm::vec3(ray.origin + t * ray.direction), glm::vec3(ray.direction), {}, true };
    }
  }
  for (int i = 0; i < count; i += packetWidth)
  {
    const int lanes = std::min(packetWidth, count - i);
    packetWidth == 16 ? tracePackets<16>(query, row.first + i, lanes) : tracePackets<8>(query, row.first + i, lanes);
  }
}

struct TileCounters
{
  std::uint64_t rays = 0;
  std::uint64_t queries = 0;
  std::uint64_t queriesMax = 0;
  std::uint64_t samples = 0;
  std::uint64_t cells = 0;
  std::uint64_t walked = 0;
  std::uint64_t lost = 0;
  std::uint64_t nan = 0;
  std::uint64_t tieRuleQueries = 0;

  /// One pixel's ray: its colour into the image (a non-finite colour is counted and stored as
  /// transparent black: no NaN reaches the image) and its counts.
  void store(const RayOutcome& outcome, std::size_t pixel, RenderResult& result)
  {
    glm::vec4 color = outcome.color;
    if (!std::isfinite(color.r) || !std::isfinite(color.g) || !std::isfinite(color.b) ||
      !std::isfinite(color.a))
    {
      ++nan;
      color = glm::vec4(0.0f);
    }
    if (result.rgba8.empty())
    {
      result.rgba[pixel] = color;
    }
    else
    {
      quantizePixel(color, &result.rgba8[4 * pixel]);
    }
    if (!result.queryCounts.empty())
    {
      result.queryCounts[pixel] = outcome.queries;
      result.sampleCounts[pixel] = outcome.samples;
      result.walkedCounts[pixel] = outcome.walkedCells;
    }
    rays += outcome.reachedMesh ? 1 : 0;
    queries += outcome.queries;
    queriesMax = std::max<std::uint64_t>(queriesMax, outcome.queries);
    samples += outcome.samples;
    cells += outcome.cellsCrossed;
    walked += outcome.walkedCells;
    lost += outcome.lost ? 1 : 0;
  }

  void addTo(RenderStats& stats) const
  {
    stats.rays += rays;
    stats.queriesTotal += queries;
    stats.queriesPerRayMax = std::max(stats.queriesPerRayMax, queriesMax);
    stats.samplesTotal += samples;
    stats.cellsCrossed += cells;
    stats.walkedCells += walked;
    stats.lostRays += lost;
    stats.nanPixels += nan;
    stats.tieRuleQueries += tieRuleQueries;
  }
};

// Embree's build progress (rtcSetSceneProgressMonitorFunction) may come from any of its
// threads at once; only the thread that commits the scene passes it on, the others learn
// whether to stop.
struct EmbreeBuildMonitor
{
  BuildProgress progress;
  std::thread::id committer;
  std::atomic<bool> stopped{ false };
};

bool monitorEmbreeBuild(void* data, double fraction)
{
  auto& monitor = *static_cast<EmbreeBuildMonitor*>(data);
  if (std::this_thread::get_id() == monitor.committer && !monitor.stopped.load())
  {
    try
    {
      monitor.progress.report(std::min(1.0, std::max(0.0, fraction)));
    }
    catch (const BuildAborted&)
    {
      monitor.stopped = true;
    }
  }
  return !monitor.stopped.load(); // false cancels the build (RTC_ERROR_CANCELLED)
}

} // namespace

EmbreeBackend::EmbreeBackend()
{
  device_ = rtcNewDevice(nullptr);
  if (!device_)
  {
    throw std::runtime_error("could not create an Embree device (error " +
      std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) + ")");
  }
  rtcSetDeviceErrorFunction(device_, recordEmbreeError, &lastError_);
  rtcSetDeviceMemoryMonitorFunction(device_, trackEmbreeMemory, &bytesInUse_);
  packetWidth_ = rtcGetDeviceProperty(device_, RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED) ? 16
    : rtcGetDeviceProperty(device_, RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED)           ? 8
                                                                                          : 0;
}

EmbreeBackend::~EmbreeBackend()
{
  release();
  rtcReleaseDevice(device_);
}

void EmbreeBackend::release()
{
  if (scene_)
  {
    rtcReleaseScene(scene_);
    scene_ = nullptr;
  }
  geometry_.reset();
  bvhBytes_ = 0;
  tetrahedra_ = {};
  affineCells_ = {};
  cellsSetUpValid_ = false;
}

void EmbreeBackend::setGeometry(
  std::shared_ptr<const MeshGeometry> geometry, const BuildProgress& progress)
{
  release();
  progress.report(0.0);
  const auto start = std::chrono::steady_clock::now();
  lastError_.clear();
  const std::ptrdiff_t bytesBefore = bytesInUse_.load();
  const FaceSet& faces = geometry->faces;
  const Mesh& mesh = geometry->mesh;

  RTCScene scene = rtcNewScene(device_);
  // Robust mode: watertight triangle tests, so rays through shared edges and vertices of the
  // face triangulation cannot slip between triangles (Embree's RTC_SCENE_FLAG_ROBUST).
  // Context filter functions: the tie rule's second query passes one (EmbreeClosestHit).
  // Compact layout and the low-quality build: on a generated 1M-tetrahedron mesh the
  // BVH takes 59 instead of 120 bytes per cell and builds in the same time; hybrid frames take
  // the same time (few queries), segment-query frames about 10% longer (Bench/RESULTS.md,
  // "Scale").
  rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION | RTC_SCENE_FLAG_COMPACT);
  rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_LOW);
  RTCGeometry triangles = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(triangles, RTC_BUFFER_TYPE_VERTEX,
    0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.pointCount()));
  // The index buffer is the face set's own (the geometry outlives the scene: geometry_).
  rtcSetSharedGeometryBuffer(triangles, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
    faces.triangles.data(), 0, sizeof(glm::u32vec3), faces.triangles.size());
  if (!vertices || !lastError_.empty())
  {
    rtcReleaseGeometry(triangles);
    rtcReleaseScene(scene);
    throw std::runtime_error("could not allocate Embree buffers: " + lastError_);
  }
  for (std::size_t i = 0; i < mesh.pointCount(); ++i)
  {
    vertices[3 * i + 0] = static_cast<float>(mesh.points[i].x);
    vertices[3 * i + 1] = static_cast<float>(mesh.points[i].y);
    vertices[3 * i + 2] = static_cast<float>(mesh.points[i].z);
  }
  rtcCommitGeometry(triangles);
  rtcAttachGeometry(scene, triangles);
  rtcReleaseGeometry(triangles);
  // Copying the buffers is about a tenth of the time, Embree's BVH build the rest.
  EmbreeBuildMonitor monitor{ progress.part(0.1, 1.0), std::this_thread::get_id() };
  rtcSetSceneProgressMonitorFunction(scene, monitorEmbreeBuild, &monitor);
  rtcCommitScene(scene);
  rtcSetSceneProgressMonitorFunction(scene, nullptr, nullptr);
  if (monitor.stopped.load())
  {
    rtcReleaseScene(scene);
    throw BuildAborted();
  }
  if (!lastError_.empty())
  {
    rtcReleaseScene(scene);
    throw std::runtime_error("could not build the Embree BVH: " + lastError_);
  }
  try
  {
    progress.report(1.0); // a stop here still keeps nothing
  }
  catch (const BuildAborted&)
  {
    rtcReleaseScene(scene);
    throw;
  }
  scene_ = scene;
  geometry_ = std::move(geometry);
  macrocells_.geometryOrScalarsChanged();
  bvhBytes_ = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, bytesInUse_.load() - bytesBefore));
  const auto stop = std::chrono::steady_clock::now();
  buildSeconds_ = geometry_->faceSetSeconds + std::chrono::duration<double>(stop - start).count();
}

std::int32_t EmbreeBackend::findCell(const glm::dvec3& localPoint) const
{
  if (!scene_)
  {
    return -1;
  }
  const glm::vec3 direction = pointQueryDirection();
  const QueryHit hit = EmbreeClosestHit{ scene_, geometry_.get(), static_cast<float>(geometry_->faceTolerance()) }(
    localPoint, direction);
  return hit.hit ? traversal::crossing(traversal::MeshScene{ *geometry_ }, hit.triangle, direction).x : -1;
}

bool EmbreeBackend::closestFace(const glm::dvec3& origin, const glm::vec3& direction, float& distance,
  std::uint32_t& triangle) const
{
  if (!scene_)
  {
    return false;
  }
  const QueryHit hit = EmbreeClosestHit{ scene_, geometry_.get(), static_cast<float>(geometry_->faceTolerance()) }(
    origin, direction);
  distance = hit.distance;
  triangle = hit.triangle;
  return hit.hit;
}

void EmbreeBackend::setScalars(std::shared_ptr<const ScalarField> field)
{
  field_ = std::move(field);
  macrocells_.geometryOrScalarsChanged();
  cellsSetUpValid_ = false;
}

// A small mesh keeps its cells set up between frames (CellSampler::useCellsSetUpAhead):
// tetrahedra (LinearTetrahedron, 64 bytes a cell) and hexahedra and wedges (AffineCell, 144),
// each table indexed by cell and kept where it takes at most this much (tetrahedra up to 2^20
// cells, the others up to 466,033). The limit is memory's, not speed's: the generated 1M
// tetrahedra render 11% faster with theirs, post.vtk's 8750 13%. Built at the first frame after
// new geometry or scalars, on all threads: about 25 ns a tetrahedron.
constexpr std::size_t CellsSetUpAheadMaxBytes = std::size_t(64) << 20;

void EmbreeBackend::setUpCellsAhead()
{
  if (cellsSetUpValid_)
  {
    return;
  }
  // Built aside and kept only once whole: a build cut short (out of memory) leaves none.
  tetrahedra_.clear();
  affineCells_.clear();
  const Mesh& mesh = geometry_->mesh;
  const std::size_t cells = mesh.cellCount();
  const auto has = [&](CellShape shape) {
    return std::find(mesh.cellShapes.begin(), mesh.cellShapes.end(), shape) != mesh.cellShapes.end();
  };
  std::vector<LinearTetrahedron> tetrahedra;
  std::vector<AffineCell> affineCells;
  if (field_->centering == ScalarCentering::Point && field_->componentCount == 1)
  {
    if (has(CellShape::Tetrahedron) && cells * sizeof(LinearTetrahedron) <= CellsSetUpAheadMaxBytes)
    {
      tetrahedra.resize(cells);
    }
    if ((has(CellShape::Hexahedron) || has(CellShape::Wedge)) && cells * sizeof(AffineCell) <= CellsSetUpAheadMaxBytes)
    {
      affineCells.resize(cells);
    }
  }
  if (!tetrahedra.empty() || !affineCells.empty())
  {
    forEachChunk(cells, 4096, BuildProgress(), [&](std::size_t, std::size_t begin, std::size_t end) {
      for (std::size_t c = begin; c < end; ++c)
      {
        const CellShape shape = mesh.cellShapes[c];
        if (shape == CellShape::Tetrahedron && !tetrahedra.empty())
        {
          tetrahedra[c] = linearTetrahedron(mesh, field_->values.data(), c);
        }
        else if ((shape == CellShape::Hexahedron || shape == CellShape::Wedge) && !affineCells.empty())
        {
          affineCells[c] = affineCell(mesh, field_->values.data(), c);
        }
      }
    });
  }
  tetrahedra_ = std::move(tetrahedra);
  affineCells_ = std::move(affineCells);
  cellsSetUpValid_ = true;
}

void EmbreeBackend::setTransferFunction(const TransferFunction& transferFunction)
{
  transferFunction_ = transferFunction;
  hasTransferFunction_ = true;
  macrocells_.transferFunctionChanged();
}

RenderResult EmbreeBackend::render(const RenderRequest& request)
{
  checkRenderInputs(request, scene_ ? geometry_.get() : nullptr, field_.get(),
    hasTransferFunction_ ? &transferFunction_ : nullptr);

  RenderResult result;
  result.width = request.camera.width;
  result.height = request.camera.height;
  const std::size_t pixels = static_cast<std::size_t>(result.width) * result.height;
  if (request.imageFormat == ImageFormat::Unorm8)
  {
    result.rgba8.assign(4 * pixels, 0);
  }
  else
  {
    result.rgba.assign(pixels, glm::vec4(0.0f));
  }
  if (request.queryCounts)
  {
    result.queryCounts.assign(pixels, 0);
    result.sampleCounts.assign(pixels, 0);
    result.walkedCounts.assign(pixels, 0);
  }

  const auto start = std::chrono::steady_clock::now();
  // Multi-component scalars take kernels of their own, so that one component's kernels do no
  // work for them.
  const bool multi = transferFunction_.mix != ComponentMix::One;
  dispatchKernel(request, field_->centering,
    [&](auto centering, auto method, auto sampling, auto integration, auto shade) {
      if (multi)
        renderTiles<centering(), method(), sampling(), integration(), shade(), true>(request, result);
      else
        renderTiles<centering(), method(), sampling(), integration(), shade(), false>(request, result);
    });
  const auto stop = std::chrono::steady_clock::now();

  finishRenderStats(result.stats, kind(), request, *geometry_,
    std::chrono::duration<double>(stop - start).count(), buildSeconds_,
    bvhBytes_ + geometry_->faces.statistics.bytes);
  result.stats.cellsSetUpBytes =
    tetrahedra_.size() * sizeof(LinearTetrahedron) + affineCells_.size() * sizeof(AffineCell);
  return result;
}

template <ScalarCentering Centering, TraversalMethod Method, Sampling Mode, Integration Integrate, bool Shade,
  bool Multi>
void EmbreeBackend::renderTiles(const RenderRequest& request, RenderResult& result)
{
  constexpr int TileSize = TileRow::Size;
  const auto tilesAcross = [](int pixels) { return (pixels + TileSize - 1) / TileSize; };
  const int width = result.width;
  // Only the pixels whose rays can meet the box of the rendered cells are traced (the rest of
  // the image stays transparent black, as a ray that misses the box leaves it): tiles over them.
  const PixelRect covered = request.camera.pixelsCovering(geometry_->boundsLower, geometry_->boundsUpper);
  const int tilesX = tilesAcross(covered.x1 - covered.x0);
  const int tilesY = tilesAcross(covered.y1 - covered.y0);
  const int tileCount = tilesX * tilesY;
  const StepTable table(transferFunction_, request.step,
    Mode == Sampling::Adaptive ? StepTable::Stores::OpticalDepth : StepTable::Stores::Opacity);
  TraversalContext context;
  context.geometry = geometry_.get();
  context.field = field_.get();
  context.table = &table;
  if constexpr (Mode == Sampling::Adaptive)
  {
    context.macrocells = &macrocells_.update(*geometry_, *field_, transferFunction_);
  }
  std::optional<ComponentStepTables> componentTables;
  if constexpr (Multi)
  {
    componentTables.emplace(transferFunction_, request.step);
    context.componentTables = &*componentTables;
    context.componentMix = static_cast<int>(transferFunction_.mix);
    context.componentCount = static_cast<int>(transferFunction_.components.size());
    context.componentWeights = transferFunction_.weights;
    context.componentColorScale = transferFunction_.colorScale;
  }
  std::optional<PiecewiseLinearTransfer> transfer;
  std::optional<ComponentTransfers> componentTransfers;
  if constexpr (Integrate == Integration::Exact)
  {
    transfer.emplace(transferFunction_);
    context.transfer = &*transfer;
    if constexpr (Multi)
    {
      componentTransfers.emplace(transferFunction_);
      context.componentTransfers = &*componentTransfers;
    }
  }
  context.step = request.step;
  context.earlyTerminationOpacity = request.earlyTerminationOpacity;
  context.shading = request.shading;
  context.clipPlanes = request.clipPlanes.empty() ? nullptr : &request.clipPlanes;
  context.faceTolerance = geometry_->faceTolerance();
  if constexpr (Centering == ScalarCentering::Point)
  {
    setUpCellsAhead();
  }

  int threadCount = request.threads > 0 ? request.threads : availableThreads();
  // At most a thread per tile of the whole image (not only of the covered part: the team, and
  // the statistics' thread count, follow the setting and the image, not the view).
  const int imageTiles = tilesAcross(width) * tilesAcross(result.height);
  threadCount = std::clamp(threadCount, 1, std::max(1, imageTiles));
  if (!arena_ || arena_->max_concurrency() != threadCount)
  {
    arena_ = std::make_unique<tbb::task_arena>(threadCount);
  }
  std::atomic<int> nextTile{ 0 };
  std::vector<TileCounters> counters(threadCount);

  // A row of a tile at a time: its rays, and their first queries as packets where the kernel's
  // first query is known before its traversal (firstQueryDistance).
  const bool packets =
    firstQueryKnownAhead<Method, Mode, Integrate>() && request.queryPackets && packetWidth_ > 0;
  // Each worker counts on its own stack and hands its counts over once, at its end: counters
  // side by side in one array shared cache lines between the cores, and every ray's counts
  // passed such a line from core to core (a tenth of a small mesh's frame; Bench/RESULTS.md,
  // "Counts kept apart").
  auto work = [&](int worker) {
    TileCounters c;
    const EmbreeClosestHit query{ scene_, geometry_.get(), static_cast<float>(context.faceTolerance), &c.tieRuleQueries };
    CellSampler<Centering> sampler(geometry_->mesh, *field_);
    if constexpr (Centering == ScalarCentering::Point)
    {
      sampler.useCellsSetUpAhead(tetrahedra_.empty() ? nullptr : tetrahedra_.data(),
        affineCells_.empty() ? nullptr : affineCells_.data());
    }
    TileRow row;
    for (int tile = nextTile++; tile < tileCount; tile = nextTile++)
    {
      const int x0 = covered.x0 + (tile % tilesX) * TileSize;
      const int y0 = covered.y0 + (tile / tilesX) * TileSize;
      const int count = std::min(x0 + TileRow::Size, covered.x1) - x0;
      for (int y = y0; y < std::min(y0 + TileSize, covered.y1); ++y)
      {
        setUpRow(request, x0, y, count, row);
        if (packets)
        {
          traceFirstQueries<Method, Mode, Integrate>(context, query, packetWidth_, count, row);
        }
        for (int i = 0; i < count; ++i)
        {
          const QueryWithFirstAnswered rayQuery{ query, row.first[i] };
          RayOutcome outcome;
          if constexpr (Integrate == Integration::Exact)
          {
            outcome = traceRayExact<Centering, Method, Multi>(context, rayQuery, row.rays[i], row.maxDistances[i], sampler);
          }
          else
          {
            outcome =
              traceRay<Centering, Method, Mode, Shade, Multi>(context, rayQuery, row.rays[i], row.maxDistances[i], sampler);
          }
          c.store(outcome, static_cast<std::size_t>(y) * width + x0 + i, result);
        }
      }
    }
    counters[worker] = c;
  };
  runTeam(*arena_, threadCount, work);
  for (const TileCounters& c : counters)
  {
    c.addTo(result.stats);
  }
  result.stats.threads = threadCount;
}

} // namespace sq
