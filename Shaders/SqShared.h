// The data that crosses the CPU/GPU boundary, compiled both as C++ (VulkanBackend.cxx) and as GLSL
// (the traversal shaders): one definition of every struct, binding and specialization constant.
// Layouts are std430 (storage buffers) and std140 (the frame's uniform block); the static_asserts
// below keep the C++ side in step (Documentation/ARCHITECTURE.md, "Where the CPU and the GPU mirror
// each other").
#ifndef SQ_SHARED_H
#define SQ_SHARED_H

#ifdef __cplusplus
#include <cstddef>
#include <cstdint>
#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>
namespace sq::gpu
{
using mat4 = glm::mat4;
using vec4 = glm::vec4;
using ivec4 = glm::ivec4;
using uvec4 = glm::uvec4;
using uint = std::uint32_t;
#endif

// Descriptor bindings of set 0. The mesh's own arrays are no bindings: the shaders reach them
// through buffer device addresses (SQ_ARRAY_*), which no binding's range limits.
#define SQ_BINDING_TLAS 0
#define SQ_BINDING_FRAME 1
#define SQ_BINDING_STEP_TABLE 2      // vec4 per entry: rgb, opacity of one step
#define SQ_BINDING_DEPTH 3           // float NDC depth per pixel (only with opaque geometry)
#define SQ_BINDING_COLOR 4           // vec4 per pixel: premultiplied RGBA
#define SQ_BINDING_COUNTS 5          // PixelCounts per pixel
#define SQ_BINDING_MACROCELLS 6      // uint per macrocell: stride in minimum steps, 0 empty (adaptive sampling)
#define SQ_BINDING_PREINTEGRATION 7  // float M(a, b) table, PreIntegration.h (exact integration)
#define SQ_BINDING_TRANSFER_KNOTS 8  // TransferKnot per knot of the piecewise linear transfer function
#define SQ_BINDING_TRANSFER_INTERVALS 9 // int per step table entry: the knot interval holding it
#define SQ_BINDING_COLOR8 10         // uint per pixel: RGBA8 (FinishFrame.comp), R in the low byte
#define SQ_BINDING_GROUP_COUNTS 11   // GroupCounts per SQ_FINISH_GROUP_SIZE pixels (FinishFrame.comp)
#define SQ_BINDING_PHASE_CLOCKS 12   // uvec2 per pixel: clock ticks in queries, in the whole pixel (CMake SQ_PHASE_CLOCKS)
#define SQ_BINDING_SUSPENDED_RAYS 13 // SuspendedRay per pixel (the split walk, Traversal.glsl)
#define SQ_BINDING_RAY_STATUS 14     // uint per pixel: SQ_RAY_* (the split walk)
#define SQ_BINDING_END 15            // one past the last binding

// The mesh's arrays on the device (Documentation/ARCHITECTURE.md, "Device limits"), each in
// chunks of 2^ChunkBits bytes (SQ_SPEC_CHUNK_BITS; one chunk where ChunkBits is 0) whose
// addresses FrameParams::meshChunks holds; read through the accessors of Bindings.glsl. As
// listed here in the general layout; the tetrahedral layout's records are SqTetrahedralLayout.h's.
#define SQ_ARRAY_POINTS 0            // vec4 per point: local-frame position
#define SQ_ARRAY_TRIANGLES 1         // TriangleRecord per triangle
#define SQ_ARRAY_FACES 2             // FaceRecord per face
#define SQ_ARRAY_CELLS 3             // uvec4 per cell: first vertex, shape | form << 8 (SQ_CELL_*), first cell-face entry, entries
#define SQ_ARRAY_CONNECTIVITY 4      // int vertex ids of the cells
#define SQ_ARRAY_CELL_FACES 5        // int per (cell, face): face id, negated-minus-one if inward
#define SQ_ARRAY_SCALARS 6           // float per point or per cell; vec4 of components (SQ_SPEC_COMPONENT_MIX not SQ_MIX_ONE)
#define SQ_ARRAY_COUNT 7
#define SQ_MAX_CHUNKS 64             // chunks of one array at the most (even: two addresses per uvec4)

// Specialization constants: the kernel compiles to only the work the scene needs.
#define SQ_SPEC_METHOD 0        // SQ_METHOD_*
#define SQ_SPEC_CELL_DATA 1     // 1: cell-centred scalars (no interpolation)
#define SQ_SPEC_DEPTH 2         // 1: opaque geometry clips rays (depth buffer read)
#define SQ_SPEC_SHAPES 3        // bit mask of the cell shapes present: 1 tet, 2 hex, 4 wedge, 8 pyramid
#define SQ_SPEC_SAMPLING 4      // 0 fixed step, 1 adaptive (macrocells)
#define SQ_SPEC_INTEGRATION 5   // 0 sampled, 1 exact (segment query, fixed sampling only)
#define SQ_SPEC_SHADING 6       // 1: gradient shading (point data, sampled integration)
#define SQ_SPEC_CLIP_PLANES 7   // number of clipping planes, 0 to SQ_MAX_CLIP_PLANES
#define SQ_SPEC_CHUNK_BITS 8    // log2 of the bytes of one chunk of the mesh's arrays; 0: each array one chunk
#define SQ_SPEC_JITTER 9        // 1: each pixel's samples shifted by its fraction of the step (sampled integration)
#define SQ_SPEC_TETRAHEDRAL_LAYOUT 10 // 1: the mesh's arrays in the tetrahedral layout (SqTetrahedralLayout.h)
#define SQ_SPEC_TILED_LAUNCH 11 // 1: the ray-tracing launch is one row of SQ_LAUNCH_TILE^2 invocations per tile (VulkanOptions::tiledLaunch)
#define SQ_SPEC_COMPONENT_MIX 12 // SQ_MIX_*: how a sample's components make its colour and opacity
#define SQ_SPEC_COUNT 13

// How the components of multi-component scalars mix (ComponentMix of TransferFunction.h). With
// SQ_MIX_ONE the scalars array holds a float per point or cell, else a vec4 of its components.
#define SQ_MIX_ONE 0
#define SQ_MIX_INDEPENDENT 1
#define SQ_MIX_VALUE_OPACITY 2
#define SQ_MIX_RGB_OPACITY 3
// The component whose gradient shades (vtkVolumeProperty: of dependent components the opacity's).
#define SQ_MIX_PRIMARY(mix) ((mix) == SQ_MIX_VALUE_OPACITY ? 1 : ((mix) == SQ_MIX_RGB_OPACITY ? 3 : 0))

// The traversal methods (TraversalMethod of RenderTypes.h, SQ_SPEC_METHOD).
#define SQ_METHOD_SEGMENT 0
#define SQ_METHOD_POINT 1
#define SQ_METHOD_HYBRID 2

// How the traversal may treat a cell (FaceSet::CellForm; the cell record's bits 8-10).
#define SQ_CELL_NOT_WALKABLE 0       // dropped, folded, self-overlapping or missing a face
#define SQ_CELL_CONVEX 1
#define SQ_CELL_STAR_SHAPED 2        // not convex, star-shaped from its vertices' centroid
#define SQ_CELL_TETRAHEDRON 3        // a convex tetrahedron of positive volume (its exit from its vertices)
#define SQ_CELL_TETRAHEDRON_INVERTED 4 // one of negative volume

#define SQ_NO_FACE 0xFFFFFFFFu       // a face id that names no face

#define SQ_MAX_CLIP_PLANES 6    // as VTK's mappers (vtkOpenGLPolyDataMapper, the GPU ray cast)
#define SQ_MAX_LIGHTS 8         // as OpenGL's fixed-function lights, which VTK's light kit fits

#define SQ_PREINTEGRATION_SIZE 256 // PreIntegrationTable::Size

#define SQ_WORKGROUP_SIZE 8     // 8 x 8 pixels per workgroup (compute path)
#define SQ_LAUNCH_TILE 8        // 8 x 8 pixels per tile of a tiled ray-tracing launch
#define SQ_FINISH_GROUP_SIZE 256 // pixels per workgroup of FinishFrame.comp, one GroupCounts each

// A pixel's ray in the split walk (Traversal.glsl, "the split walk"): SQ_BINDING_RAY_STATUS.
#define SQ_RAY_FRESH 0u     // not started this frame (the buffer is cleared to 0 per frame)
#define SQ_RAY_PENDING 1u   // stopped before a query (SuspendedRay::queryOrigin, queryDirection)
#define SQ_RAY_ANSWERED 2u  // the query pass answered it (SuspendedRay::answer)
#define SQ_RAY_ABANDONED 3u // a second query in one locate: the finisher takes it
#define SQ_RAY_DONE 4u      // colour and counters written

// MeshGeometry::InPlaneCosine: a ray whose direction makes at most this cosine with a face's
// unit normal lies in the face's plane.
#define SQ_IN_PLANE_COSINE 1e-6

// One triangle of the face set: the unit normal of its face (the inner cell's outward
// direction) and the face it belongs to.
struct TriangleRecord
{
  vec4 normal;      // xyz: unit normal; w: 0
  ivec4 face;       // x: face index; y, z, w: the triangle's vertex ids in its winding
};

// One unique face: the cells on its two sides (-1: outside the mesh) and its triangles.
struct FaceRecord
{
  ivec4 cells;      // x: inner cell, y: outer cell, z: first triangle, w: triangle count, plus
                    // SQ_FACE_FOLDED where the face is folded (FaceSet::folded)
};
#define SQ_FACE_FOLDED 0x40000000
// The outer cell the GPU's face records (both layouts) hold for a boundary face on the mesh's
// convex hull (MeshGeometry::onHull); -1 for the other boundary faces.
#define SQ_OUTSIDE_HULL -2

// One knot of the piecewise linear transfer function (PreIntegration.h).
struct TransferKnot
{
  vec4 value;       // rgb, extinction tau per unit length
  vec4 position;    // x: table coordinate; y: 1 / (the next knot's x - x), 0 at the last knot; zw: 0
};

struct PixelCounts
{
  uvec4 counts;     // x: queries, y: samples, z: cells crossed, w: bit 0 reached the mesh, bit 1 lost,
                    // bits 2-15 tie-rule queries (RenderStats::tieRuleQueries, at most 16383),
                    // bits 16-31 cells walked into (RenderStats::walkedCells, at most 65535)
};

// The sums of PixelCounts over one workgroup of FinishFrame.comp (SQ_FINISH_GROUP_SIZE pixels),
// which the host adds up in 64 bits: what a frame's statistics need, 48 bytes per 256 pixels
// instead of 16 bytes per pixel. A 32-bit sum of 256 pixels holds up to 16.7M samples per ray.
struct GroupCounts
{
  uvec4 rays;       // x: rays that reached the mesh, y: lost rays, z: tie-rule queries, w: cells walked into
  uvec4 queries;    // x: queries, y: the most queries of one ray, z: samples, w: cells crossed
  uvec4 pixels;     // x: pixels whose colour was not finite (written as 0), yzw: 0
};

// Per-frame parameters (std140 uniform block).
struct FrameParams
{
  mat4 ndcToLocal;          // normalized device coordinates to the mesh's local frame
  vec4 boundsLower;         // xyz: local-frame bounds of the rendered cells
  vec4 boundsUpper;
  vec4 pointQueryDirection; // xyz: fixed direction of point-query rays
  // The step table (StepTable of TransferFunction.h): entry = (scalar - tableScalarMin) *
  // tableEntriesPerUnit, clamped to [0, tableLastEntry].
  float tableScalarMin;
  float tableEntriesPerUnit;
  float tableLastEntry;
  float step;                    // the step (fixed sampling) or the minimum step (adaptive), local units
  float faceTolerance;           // MeshGeometry::faceTolerance()
  float earlyTerminationOpacity; // a ray stops once its opacity reaches this
  uint width;                    // the image, in pixels
  uint height;
  // The pixel rays' end points on the near and far planes, affine in the pixel centre (x, y):
  // corner + x * dx + y * dy, computed on the host in double. A float unprojection through
  // ndcToLocal loses the near point when far / near is large (a camera inside the mesh).
  vec4 nearCorner;
  vec4 nearDx;
  vec4 nearDy;
  vec4 farCorner;
  vec4 farDx;
  vec4 farDy;
  // Adaptive sampling: the macrocell grid (Macrocells.h).
  vec4 macrocellLower;      // xyz: local-frame corner
  vec4 macrocellSize;       // xyz: one macrocell's size
  vec4 macrocellDims;       // xyz: macrocells per axis (whole numbers)
  // Exact integration: the transfer function's table coordinates as the step table's
  // (coordinate = (scalar - transferScalarMin) * transferEntriesPerUnit, at most
  // transferLastEntry), and the scalar tolerance that decides how many pieces a curved
  // cell's segment is cut into (1e-3 of the range, SqCompositing.h curvedSegmentPieces).
  float transferScalarMin;
  float transferEntriesPerUnit;
  float transferLastEntry;
  float curvedSegmentTolerance;
  vec4 shading;             // ambient, diffuse, specular, specular power (Shading of RenderTypes.h)
  // The clipping planes (RenderRequest::clipPlanes), local frame: xyz . p + w >= 0 is kept.
  vec4 clipPlanes[SQ_MAX_CLIP_PLANES];
  // Shading's lights (Shading::lights of RenderTypes.h; a white headlight where it has none).
  vec4 lightDirections[SQ_MAX_LIGHTS]; // xyz: unit, towards the light, local frame; w 1: headlight
  vec4 lightDiffuse[SQ_MAX_LIGHTS];    // rgb: colour times intensity
  vec4 lightSpecular[SQ_MAX_LIGHTS];
  uvec4 lightCount;                    // x: the lights in use
  // Multi-component scalars (SQ_SPEC_COMPONENT_MIX, ComponentStepTables of TransferFunction.h):
  // component j's table in the step table: x its scalar at entry 0, y entries per scalar unit,
  // z its last entry, w its first entry.
  vec4 componentTables[4];
  vec4 componentWeights;               // SQ_MIX_INDEPENDENT: each component's attenuation times this
  vec4 componentMix;                   // x: components, y: SQ_MIX_RGB_OPACITY's colour scale; zw: 0
  vec4 componentKnots;                 // exact integration: component j's first knot in the knots buffer
  // The mesh's arrays: chunk c of array a (SQ_ARRAY_*) starts at the device address in
  // meshChunks[(a * SQ_MAX_CHUNKS + c) / 2], .xy for an even c and .zw for an odd one (the low
  // and the high 32 bits).
  uvec4 meshChunks[SQ_ARRAY_COUNT * SQ_MAX_CHUNKS / 2];
  // x: the triangles of each bottom-level acceleration structure but the last (a hit's triangle
  // is its instance times x plus its primitive); yzw: 0.
  uvec4 structures;
};

// One suspended ray of the split walk: the sample loop's state where it stopped before a query
// (SqRayLoops.h traceSamples: the sample's index, the next one's, the segment state, the outcome
// so far), the query, and its answer.
struct SuspendedRay
{
  vec4 color;            // RayOutcome::color
  uvec4 counts;          // RayOutcome::queries, samples, cellsCrossed, walkedCells
  ivec4 loop;            // k, nextK, flags (1 reached the mesh, 2 lost), tie-rule queries so far
  ivec4 segmentIds;      // SegmentState::cell, cellAfter, endFace (as int), exitClear
  vec4 segmentDistances; // SegmentState::end, cellAfterEntry, queriedFrom; w unused
  vec4 queryOrigin;      // xyz: the query's origin (w unused)
  vec4 queryDirection;   // xyz: its direction
  uvec4 answer;          // hit, triangle, tie-rule queries it took, distance's bits
};

#ifdef __cplusplus
static_assert(sizeof(SuspendedRay) == 128, "std430 layout of SuspendedRay");
static_assert(sizeof(TriangleRecord) == 32, "std430 layout of TriangleRecord");
static_assert(sizeof(FaceRecord) == 16, "std430 layout of FaceRecord");
static_assert(sizeof(PixelCounts) == 16, "std430 layout of PixelCounts");
static_assert(sizeof(GroupCounts) == 48, "std430 layout of GroupCounts");
static_assert(sizeof(TransferKnot) == 32, "std430 layout of TransferKnot");
static_assert(sizeof(FrameParams) == 64 + 55 * 16 + SQ_ARRAY_COUNT * SQ_MAX_CHUNKS * 8, "std140 layout of FrameParams");
// std140 packs the eight scalars after pointQueryDirection into two 16-byte slots.
static_assert(offsetof(FrameParams, tableScalarMin) == 112 && offsetof(FrameParams, height) == 140 &&
    offsetof(FrameParams, nearCorner) == 144 && offsetof(FrameParams, transferScalarMin) == 288 &&
    offsetof(FrameParams, shading) == 304 && offsetof(FrameParams, clipPlanes) == 320 &&
    offsetof(FrameParams, lightDirections) == 416 && offsetof(FrameParams, lightCount) == 800 &&
    offsetof(FrameParams, componentTables) == 816 && offsetof(FrameParams, meshChunks) == 928,
  "std140 offsets of FrameParams");
} // namespace sq::gpu
#endif

#endif // SQ_SHARED_H
