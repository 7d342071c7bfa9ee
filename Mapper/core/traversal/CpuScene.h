// The CPU's scene for the traversal that Shaders/ writes once for both cores (SqCellExits.h,
// SqCellSearch.h, SqSegments.h, SqRayLoops.h; SqLanguage.h has the bridge): the accessors of the
// mesh over MeshGeometry (the face set, the points in double), the kernel's query (Embree's, a
// test's brute force), its double-precision sampler (CellSampler.h) and the frame's tables. The
// GPU's accessors are Shaders/Bindings.glsl's and Traversal.glsl's, in the same order: mesh,
// query, sampler, frame. Each is a line or two over the core's own arrays: what they read
// differs between the cores, what the traversal does with it does not.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "CellSampler.h"
#include "FaceSet.h"
#include "Macrocells.h"
#include "MeshGeometry.h"
#include "PreIntegration.h"
#include "RenderTypes.h"
#include "SqCompositing.h"
#include "SqTraversalTypes.h"
#include "TransferFunction.h"

namespace sq
{

/// What a frame's kernels read besides the mesh (one per frame, shared by its rays).
struct TraversalContext
{
  const MeshGeometry* geometry = nullptr;
  const ScalarField* field = nullptr;
  /// Sampling::Fixed: rgb and the opacity of one step. Sampling::Adaptive: rgb and the optical
  /// depth of one minimum step (StepTable::Stores::OpticalDepth).
  const StepTable* table = nullptr;
  /// The step (Sampling::Fixed) or the minimum step (Sampling::Adaptive).
  double step = 0.0;
  /// Sampling::Adaptive only: the macrocells with their strides.
  const MacrocellGrid* macrocells = nullptr;
  /// Integration::Exact only: the transfer function as linear pieces.
  const PiecewiseLinearTransfer* transfer = nullptr;
  /// Multi-component kernels only: how the components mix (SQ_MIX_*), their tables (optical
  /// depth of one step), count, weights and RGB colour scale (TransferFunction's).
  int componentMix = SQ_MIX_ONE;
  const ComponentStepTables* componentTables = nullptr;
  /// Integration::Exact: the components' functions as linear pieces.
  const ComponentTransfers* componentTransfers = nullptr;
  int componentCount = 1;
  glm::vec4 componentWeights{ 1.0f };
  float componentColorScale = 1.0f;
  /// Used where the kernel is compiled with Shade.
  Shading shading;
  /// RenderRequest::clipPlanes, or null where there are none (no work per ray then).
  const std::vector<glm::dvec4>* clipPlanes = nullptr;
  float earlyTerminationOpacity = 0.99f;
  /// MeshGeometry::faceTolerance(): a query hit closer than this is on the face it hit.
  double faceTolerance = 0.0;
};

using QueryHit = traversal::QueryHit;
using RayOutcome = traversal::RayOutcome;

} // namespace sq

namespace sq::traversal
{

/// The mesh alone: what SqCellExits.h's cell functions and the face-crossing rule read (the
/// Embree query's filter, tests).
struct MeshScene
{
  static constexpr int TetrahedralLayout = 0; // SQ_K: any cell (the GPU's layouts: SqTetrahedralLayout.h)
  const MeshGeometry& geometry;
};

/// The mesh and the frame's context: what the clipping of a ray reads.
struct FrameScene
{
  static constexpr int TetrahedralLayout = 0;
  const MeshGeometry& geometry;
  const TraversalContext& context;
};

/// One kernel's scene: its constants (SQ_K of SqLanguage.h) from its template arguments, the
/// mesh, the frame's context, the query (closestFace) and the worker's sampler. Multi: the
/// kernel for multi-component scalars (componentMix() from the context; SQ_MIX_ONE, a constant,
/// in every other kernel).
template <ScalarCentering Centering, TraversalMethod TheMethod, Sampling Mode, bool Shaded, class Query,
  bool Multi = false>
struct CpuScene
{
  static constexpr bool MultiComponent = Multi;
  static constexpr int Method = static_cast<int>(TheMethod);
  static constexpr int CellData = Centering == ScalarCentering::Cell ? 1 : 0;
  static constexpr int Adaptive = Mode == Sampling::Adaptive ? 1 : 0;
  static constexpr int Shade = Shaded ? 1 : 0;
  static constexpr int TetrahedralLayout = 0; // any cell (the GPU's layouts: SqTetrahedralLayout.h)
  static_assert(static_cast<int>(TraversalMethod::Segment) == SQ_METHOD_SEGMENT &&
      static_cast<int>(TraversalMethod::Point) == SQ_METHOD_POINT &&
      static_cast<int>(TraversalMethod::Hybrid) == SQ_METHOD_HYBRID,
    "SQ_METHOD_* are TraversalMethod's values");

  const MeshGeometry& geometry;
  const TraversalContext& context;
  const Query& query;
  CellSampler<Centering>& sampler;
};

static_assert(FaceSet::CellNotWalkable == SQ_CELL_NOT_WALKABLE && FaceSet::CellConvex == SQ_CELL_CONVEX &&
    FaceSet::CellStarShaped == SQ_CELL_STAR_SHAPED && FaceSet::CellTetrahedron == SQ_CELL_TETRAHEDRON &&
    FaceSet::CellTetrahedronInverted == SQ_CELL_TETRAHEDRON_INVERTED,
  "SQ_CELL_* are FaceSet::CellForm's values");

// clang-format off
// ---- the mesh (SqCellExits.h says what each answers) ----
template <class S> const glm::dvec3& meshPoint(const S& s, uint id) { return s.geometry.mesh.points[id]; }
template <class S> uvec3 triangleVertices(const S& s, uint t) { return s.geometry.faces.triangles[t]; }
template <class S> glm::dvec3 triangleNormal(const S& s, uint t) { return s.geometry.triangleNormal(t); }
template <class S> uint triangleFace(const S& s, uint t) { return s.geometry.faces.faceOfTriangle(t); }
template <class S> ivec2 faceCells(const S& s, uint f) { const Face& face = s.geometry.faces.faces[f]; return ivec2(face.innerCell, face.outerCell); }
template <class S> uvec2 faceTriangles(const S& s, uint f) { const IndexRange r = s.geometry.faces.triangleRange(f); return uvec2(r.begin, r.end); }
template <class S> bool faceFolded(const S& s, uint f) { return s.geometry.faces.folded(f); }
template <class S> bool faceOnHull(const S& s, uint f) { return s.geometry.onHull(f); }
template <class S> uvec2 cellFaceEntries(const S& s, int cell) { const IndexRange r = s.geometry.faces.cellFaceRange(std::size_t(cell)); return uvec2(r.begin, r.end); }
template <class S> uint cellFaceAt(const S& s, uint k) { return s.geometry.faces.cellFace(k); }
template <class S> double cellFaceOutward(const S& s, uint k) { return s.geometry.faces.cellFaceOutward(k); }
template <class S> int cellForm(const S& s, int cell) { return s.geometry.faces.cellForm[std::size_t(cell)]; }
template <class S> int cellShape(const S& s, int cell) { return static_cast<int>(s.geometry.mesh.cellShapes[std::size_t(cell)]); }
template <class S> int cellVertex(const S& s, int cell, int i) { return s.geometry.mesh.cellVertices(std::size_t(cell))[i]; }
template <class S> float scalarAt(const S& s, uint i) { return s.context.field->values[i]; }
template <class S> const glm::dvec3& boundsLower(const S& s) { return s.geometry.boundsLower; }
template <class S> const glm::dvec3& boundsUpper(const S& s) { return s.geometry.boundsUpper; }

// ---- the query and the sampler ----
template <class S> QueryHit closestFace(const S& s, const glm::dvec3& origin, const glm::vec3& d) { return s.query(origin, d); }
template <class S> void samplerPrepare(const S& s, int cell) { s.sampler.prepare(cell); }
template <class S> float samplerValue(const S& s, const glm::dvec3& p) { return s.sampler.value(p); }
template <class S> glm::dvec3 samplerGradient(const S& s) { return s.sampler.gradient(); }
template <class S> glm::vec4 samplerComponents(const S& s, const glm::dvec3& p) { return s.sampler.components(p); }
template <class S> glm::dvec3 samplerComponentGradient(const S& s, int k) { return s.sampler.componentGradient(k); }

// ---- the frame's tables (TraversalContext) ----
template <class S> glm::vec4 stepTableEntry(const S& s, float value) { return s.context.table->lookup(value); }
template <class S> int componentMix(const S& s) { return S::MultiComponent ? s.context.componentMix : SQ_MIX_ONE; }
template <class S> int componentCount(const S& s) { return s.context.componentCount; }
template <class S> glm::vec4 componentTableEntry(const S& s, int j, float value) { return s.context.componentTables->lookup(j, value); }
template <class S> const glm::vec4& componentWeights(const S& s) { return s.context.componentWeights; }
template <class S> void integrateComponents(const S& s, const glm::vec4& v0, const glm::vec4& v1, float length, glm::vec4& color) { s.context.componentTransfers->integrate(v0, v1, length, color); }
template <class S> float componentColorScale(const S& s) { return s.context.componentColorScale; }
template <class S> glm::vec3 shadeColor(const S& s, const glm::vec3& rgb, const glm::dvec3& gradient, const glm::vec3& view) { return s.context.shading.apply(rgb, gradient, view); }
template <class S> void integrateSegment(const S& s, float v0, float v1, float length, glm::vec4& color) { s.context.transfer->integrate(v0, v1, length, color); }
template <class S> int clipPlaneCount(const S& s) { return s.context.clipPlanes ? static_cast<int>(s.context.clipPlanes->size()) : 0; }
template <class S> glm::dvec3 clipPlaneNormal(const S& s, int i) { return glm::dvec3((*s.context.clipPlanes)[std::size_t(i)]); }
template <class S> double clipPlaneOffset(const S& s, int i) { return (*s.context.clipPlanes)[std::size_t(i)].w; }
template <class S> const glm::dvec3& macrocellLower(const S& s) { return s.context.macrocells->lower; }
template <class S> const glm::dvec3& macrocellSize(const S& s) { return s.context.macrocells->size; }
template <class S> glm::dvec3 macrocellDims(const S& s) { return glm::dvec3(s.context.macrocells->dims); }
template <class S> int macrocellStride(const S& s, uint index) { return s.context.macrocells->strides[index]; }
// clang-format on

} // namespace sq::traversal
