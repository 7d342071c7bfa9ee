// What a backend is asked to render and what it hands back.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "Camera.h"

namespace sq
{

/// How the cell holding a sample is found (Documentation/ARCHITECTURE.md, "The idea").
enum class TraversalMethod : std::uint8_t
{
  /// Ray-guided segment query (Rajendiran, Sarton, Dischler): from the first sample in a cell a
  /// ray along the view direction; the closest face names the cell and its exit distance, and
  /// every sample before the exit is taken without another query.
  Segment = 0,
  /// Point query (Wald et al. HPG 2019; Morrical et al. TVCG 2022): from every sample a ray in
  /// one fixed direction; the closest face, front or back, names the cell.
  Point = 1,
  /// Segment query where the ray cannot be followed otherwise, and elsewhere a walk from cell to
  /// cell through the exit face (Bunyk et al. 1997; Viskores' ConnectivityTracer): a segment query
  /// finds the first cell and every re-entry; from there the next cell is the one behind the
  /// exit face and its exit comes from its own planes, until walking cannot be trusted (a
  /// non-convex or folded cell, a tie at an edge or vertex, a cell the ray only touches, the
  /// mesh's boundary). Documentation/ARCHITECTURE.md, "The traversal methods".
  Hybrid = 2,
};

const char* traversalMethodName(TraversalMethod method);
/// Parses "segment", "point" or "hybrid"; false for anything else.
bool parseTraversalMethod(const std::string& text, TraversalMethod& method);

/// Where samples are taken along a ray.
/// The form of the image a backend hands back (RenderResult).
enum class ImageFormat : std::uint8_t
{
  /// Premultiplied RGBA as floats (RenderResult::rgba): what accuracy measurements read.
  Float = 0,
  /// The same to 8 bits per channel (RenderResult::rgba8, quantizeImage's rounding): what a
  /// window shows, a quarter of the bytes a GPU sends back.
  Unorm8 = 1,
};

enum class Sampling : std::uint8_t
{
  /// A sample every RenderRequest::step.
  Fixed = 0,
  /// Adaptive sampling and empty-space skipping (Macrocells.h): RenderRequest::step is the
  /// minimum step; each macrocell samples at 1, 2, 4 or 8 times it, or is skipped.
  Adaptive = 1,
};

/// How a ray's color is integrated.
enum class Integration : std::uint8_t
{
  /// Point samples composited front to back (emission-absorption, rectangle rule).
  Sampled = 0,
  /// Each cell's whole segment, entry to exit, integrated in closed form through the piecewise
  /// linear transfer function (PreIntegration.h). Needs segment query: it is what tells where
  /// a cell ends.
  Exact = 1,
};

const char* samplingName(Sampling sampling);
const char* integrationName(Integration integration);
/// Parse "fixed" / "adaptive" and "sampled" / "exact"; false for anything else.
bool parseSampling(const std::string& text, Sampling& sampling);
bool parseIntegration(const std::string& text, Integration& integration);

/// A light of the scene (VTK's vtkLight): a headlight sits at the camera, so its direction is
/// each ray's own way back to the viewer; any other light shines from `direction` (unit,
/// towards the light, mesh's local frame) onto every sample alike.
struct Light
{
  bool headlight = true;
  glm::vec3 direction{ 0.0f, 0.0f, 1.0f };
  glm::vec3 diffuse{ 1.0f };  ///< colour times intensity
  glm::vec3 specular{ 1.0f }; ///< colour times intensity
};

/// Gradient shading (vtkVolumeProperty's Shade with its ambient, diffuse, specular and
/// specular power): with n the unit gradient, v the direction to the viewer and for each light
/// l the direction to it and h the half vector of l and v, a sample of colour c becomes
/// ambient c + sum over the lights of (diffuse |n.l| D_l c + specular |n.h|^power S_l), clamped to
/// [0, 1] (two-sided, as VTK's volume shading; D_l, S_l the light's diffuse and specular
/// colours; Shaders/SqCompositing.h). Where the gradient vanishes only the ambient term remains.
/// No lights: one white headlight (VTK's default light). Point data only.
struct Shading
{
  bool enabled = false;
  float ambient = 0.1f;
  float diffuse = 0.7f;
  float specular = 0.2f;
  float specularPower = 10.0f;
  std::vector<Light> lights; ///< at most SQ_MAX_LIGHTS (8); empty: a white headlight

  /// The lights that shine: `lights`, or where it is empty the one white headlight.
  const std::vector<Light>& shiningLights() const;
  glm::vec3 apply(const glm::vec3& color, const glm::dvec3& gradient, const glm::vec3& viewDirection) const;
};

struct RenderRequest
{
  Camera camera;
  TraversalMethod method = TraversalMethod::Segment;
  /// Distance between samples along a ray, in the mesh's units; with Sampling::Adaptive the
  /// minimum distance. Integration::Exact takes no samples; the step is not used there.
  double step = 0.0;
  Sampling sampling = Sampling::Fixed;
  Integration integration = Integration::Sampled;
  /// Gradient shading; refused with cell data and with exact integration (validate()).
  Shading shading;
  /// Sampled integration: each pixel's samples shifted along its ray by its own fraction of the
  /// step (sampleJitter of Shaders/SqRayLoops.h: the same every frame), so that the samples of
  /// neighbouring rays do not lie on the same distances and their slices show no bands (VTK's
  /// GPU ray cast mapper's UseJittering). Exact integration takes no samples: not used there.
  bool jitter = false;
  /// A ray stops once its accumulated opacity reaches this (VTK's ray cast mapper uses 0.99).
  float earlyTerminationOpacity = 0.99f;
  /// Optional per-pixel depth of opaque geometry, normalized device z in [-1, 1], row-major
  /// with y = 0 at the bottom; empty when the scene has no opaque geometry.
  std::vector<float> depthNdc;
  /// Also return the number of queries each pixel's ray made, its samples and the cells it walked
  /// into (RenderResult::queryCounts, sampleCounts, walkedCounts).
  bool queryCounts = false;
  /// RenderResult::rgba (Float) or RenderResult::rgba8 (Unorm8).
  ImageFormat imageFormat = ImageFormat::Float;
  /// Clipping planes, local frame: the half-space dot(xyz, p) + w >= 0 of each is kept (the
  /// side the normal points to, as VTK's AddClippingPlane); at most SQ_MAX_CLIP_PLANES (6).
  /// Only the ray's interval changes: the samples stay where they are without planes.
  std::vector<glm::dvec4> clipPlanes;
  /// Worker threads of the CPU core; 0: every thread the process may run on (availableThreads).
  int threads = 0;
  /// Embree: the first queries of neighbouring rays traced together as one packet, where the
  /// kernel's first query is known before its traversal; false traces each alone (the
  /// benchmarks' baseline, same image).
  bool queryPackets = true;

  /// Empty string when usable, else what is wrong.
  std::string validate() const;
  /// Whether the samples are jittered: `jitter` asked for with sampled integration (exact
  /// integration takes no samples).
  bool jittersSamples() const { return jitter && integration == Integration::Sampled; }
};

/// The fixed direction of point-query rays. Any direction works (Wald et al. 2019); one that
/// is not aligned with the axes or with the diagonals of axis-aligned grids keeps query rays
/// away from the edges and faces of structured-looking meshes.
inline glm::vec3 pointQueryDirection()
{
  return glm::normalize(glm::vec3(0.267261f, 0.534522f, 0.801784f)); // (1, 2, 3) / sqrt(14)
}

/// Per-frame figures (Documentation/ARCHITECTURE.md, "Diagnostics").
struct RenderStats
{
  std::string backend;
  std::string method;
  std::string sampling;
  std::string integration;
  bool shaded = false;
  bool jittered = false; ///< samples shifted per pixel (RenderRequest::jitter, sampled integration)
  std::string device; ///< the Vulkan device's name (empty for Embree)
  int width = 0;
  int height = 0;
  int threads = 0; ///< the CPU core's worker threads for the frame (0 on the GPU)
  double buildSeconds = 0.0; ///< faces + acceleration structure, last build
  double renderSeconds = 0.0;
  /// GPU time of the frame's passes from the device's timestamps (0 on the CPU and where the
  /// queue writes none): the traversal (queries, walk, sampling and compositing, one kernel),
  /// the finishing pass (FinishFrame.comp), the copies the host reads.
  double deviceTraversalSeconds = 0.0;
  double deviceFinishSeconds = 0.0;
  double deviceCopySeconds = 0.0;
  /// Of deviceTraversalSeconds, with the split walk (deviceSplitRounds > 0): its walker passes
  /// together and its query passes together (the rest: the finisher).
  double deviceSplitWalkSeconds = 0.0;
  double deviceSplitQuerySeconds = 0.0;
  /// The diagnostic build's (CMake SQ_PHASE_CLOCKS) share of the traversal's shader-clock ticks,
  /// summed over the pixels, spent in queries (the rest: walking, sampling, compositing); -1
  /// where not measured.
  double deviceQueryTickShare = -1.0;
  std::uint64_t rays = 0; ///< rays that reached the mesh's bounding box
  std::uint64_t queriesTotal = 0;
  double queriesPerRayMean = 0.0;
  std::uint64_t queriesPerRayMax = 0;
  std::uint64_t samplesTotal = 0;
  std::uint64_t cellsCrossed = 0; ///< segments of a ray spent in one cell, summed over rays
  /// Hybrid traversal: cells entered by walking through an exit face instead of by a query
  /// (including cells passed between two samples); 0 for the other methods.
  std::uint64_t walkedCells = 0;
  /// Rays on which a query found no face although the ray was inside the mesh (found by
  /// walking from the last cell crossed); every such query is recovered by that walk.
  std::uint64_t lostRays = 0;
  /// Queries whose first answer, the plain closest face, was an entry face (outside the mesh,
  /// or a crack) and which were asked again with the tie rule that passes entry faces over: the
  /// only queries that run the per-candidate filter (Embree) or any-hit shader (Vulkan).
  std::uint64_t tieRuleQueries = 0;
  std::uint64_t nanPixels = 0; ///< pixels whose computed color was not finite (written as 0)
  /// What the backend keeps for the geometry: the face set and Embree's BVH (host memory) on
  /// the CPU; the device buffers and acceleration structure (device memory) on the GPU.
  std::uint64_t accelerationStructureBytes = 0;
  std::uint64_t faceSetBytes = 0; ///< the face set's arrays (host memory, both backends)
  /// The CPU's cells set up ahead for the scalars (host memory; 0 where none are kept: large
  /// meshes, cell data, multi-component data, the GPU).
  std::uint64_t cellsSetUpBytes = 0;
  std::uint64_t deviceBytes = 0; ///< GPU memory of the geometry (0 on the CPU)
  /// Of deviceBytes, the mesh's arrays (the rest: the acceleration structures), in deviceLayout
  /// ("general" or "tetrahedral": DeviceMesh; empty on the CPU).
  std::uint64_t deviceMeshBytes = 0;
  std::string deviceLayout;
  /// Vulkan: the split walk's rounds of queries this frame took (Shaders/Traversal.glsl); 0 where
  /// one traversal kernel traced it (the ray-query path, other methods, exact integration).
  int deviceSplitRounds = 0;
  std::uint64_t renderedCells = 0;
  std::uint64_t degenerateCellsDropped = 0;
  std::uint64_t invertedCellsReoriented = 0;
  /// Boundary faces, and those of them on the convex hull (rays leaving through these need no
  /// query for a re-entry: MeshGeometry::onHull).
  std::uint64_t boundaryFaces = 0;
  std::uint64_t hullFaces = 0;

  /// The statistics as one JSON object (keys of the sq-render stats file).
  std::string toJson(const std::string& mapperName) const;
};

struct RenderResult
{
  int width = 0;
  int height = 0;
  /// Premultiplied RGBA, row-major, y = 0 at the bottom (ImageFormat::Float; else empty).
  std::vector<glm::vec4> rgba;
  /// The same, 4 bytes per pixel (ImageFormat::Unorm8; else empty).
  std::vector<std::uint8_t> rgba8;
  /// Queries per pixel, and samples and cells walked into per pixel (only when
  /// RenderRequest::queryCounts is set; cells walked saturate at 65535 on the GPU).
  std::vector<std::uint32_t> queryCounts;
  std::vector<std::uint32_t> sampleCounts;
  std::vector<std::uint32_t> walkedCounts;
  RenderStats stats;
};

/// One pixel to 8 bits per channel into out[0..3], 255 clamp(v, 0, 1) rounded (shared::unorm8,
/// as the GPU does).
void quantizePixel(const glm::vec4& rgba, std::uint8_t* out);
/// `rgba` to 8 bits per channel, pixel by pixel (quantizePixel).
std::vector<std::uint8_t> quantizeImage(const std::vector<glm::vec4>& rgba);

/// Colors a query-count image as in the paper's Figure 3: blue for 0 through cyan, green and
/// yellow to red for `maxCount` (the image's maximum when 0). Returns 8-bit RGB, row-major.
std::vector<std::uint8_t> colorQueryCounts(
  const std::vector<std::uint32_t>& counts, std::uint32_t maxCount = 0);

} // namespace sq
