#include "FaceSet.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include <glm/geometric.hpp>

#include "CellGeometry.h"
#include "Parallel.h"

namespace sq
{

namespace
{

// Cells, faces and vertices are handled in chunks of this many, in parallel (Parallel.h).
constexpr std::size_t Grain = std::size_t(1) << 16;

enum CellFlags : std::uint8_t
{
  CellRendered = 1,
  CellInverted = 2, // negative volume: the cell's table faces point inwards
};

// A face of a cell as (cell << 3) | local face: what the buckets of the matching sort.
using FaceRecord = std::uint64_t;
inline FaceRecord faceRecord(std::size_t cell, int localFace)
{
  return (static_cast<FaceRecord>(cell) << 3) | static_cast<FaceRecord>(localFace);
}
inline std::int32_t recordCell(FaceRecord r) { return static_cast<std::int32_t>(r >> 3); }
inline int recordFace(FaceRecord r) { return static_cast<int>(r & 7); }

using FaceKey = std::array<std::uint32_t, 4>;
constexpr std::uint32_t NoVertex = std::numeric_limits<std::uint32_t>::max();
// A cell-face slot with no face (a third cell on a non-manifold face), until compactCellFaces.
constexpr std::int32_t NoFace = std::numeric_limits<std::int32_t>::min();

// The face's global vertex ids, sorted; unused slots hold NoVertex, the largest id, so they stay
// last. Two cells share a face exactly when their keys are equal.
FaceKey faceKey(const Mesh& mesh, FaceRecord record)
{
  const std::int32_t cell = recordCell(record);
  const CellFaceTable& table = cellFaceTable(mesh.cellShapes[cell]);
  const std::int32_t* ids = mesh.cellVertices(cell);
  const int f = recordFace(record);
  FaceKey key = { NoVertex, NoVertex, NoVertex, NoVertex };
  for (int k = 0; k < table.faceSize[f]; ++k)
  {
    key[k] = static_cast<std::uint32_t>(ids[table.faces[f][k]]);
  }
  std::sort(key.begin(), key.end());
  return key;
}

// The face's global vertex ids as seen from `record`'s cell, wound outwards from that cell.
int outwardVertices(const Mesh& mesh, const std::vector<std::uint8_t>& flags, FaceRecord record, std::int32_t* out)
{
  const std::int32_t cell = recordCell(record);
  const CellFaceTable& table = cellFaceTable(mesh.cellShapes[cell]);
  const std::int32_t* ids = mesh.cellVertices(cell);
  const int f = recordFace(record);
  const bool reversed = (flags[cell] & CellInverted) != 0;
  const int size = table.faceSize[f];
  for (int k = 0; k < size; ++k)
  {
    out[k] = ids[table.faces[f][reversed ? size - 1 - k : k]];
  }
  return size;
}

// True when `b` lists the same polygon as `a` in the same cyclic direction.
bool sameCyclicOrder(const std::int32_t* a, const std::int32_t* b, int n)
{
  int start = 0;
  while (start < n && a[start] != b[0])
  {
    ++start;
  }
  return start < n && a[(start + 1) % n] == b[1];
}

// The triangles of a face with `n` outward vertices: a fan from vertex `first`, which for a quad
// is its smallest global id, so that both of its cells agree on the diagonal
// (Documentation/ARCHITECTURE.md, "The face set's orientation"). Triangle k (1 <= k <= n - 2) is
// (first, first + k, first + k + 1).
int fanStart(const std::int32_t* vertices, int n)
{
  int first = 0;
  for (int k = 1; k < n; ++k)
  {
    first = vertices[k] < vertices[first] ? k : first;
  }
  return n == 4 ? first : 0;
}

glm::u32vec3 fanTriangle(const std::int32_t* vertices, int n, int first, int k)
{
  return glm::u32vec3(static_cast<std::uint32_t>(vertices[first]),
    static_cast<std::uint32_t>(vertices[(first + k) % n]), static_cast<std::uint32_t>(vertices[(first + k + 1) % n]));
}

// Per chunk of cells: what the classification counted.
struct CellTotals
{
  std::size_t dropped = 0, inverted = 0;
  double volume = 0.0;
};

// 1. Classify cells (dropped, inverted, rendered).
std::vector<std::uint8_t> classifyCells(const Mesh& mesh, FaceSet& set, const BuildProgress& progress)
{
  const std::size_t cellCount = mesh.cellCount();
  std::vector<std::uint8_t> flags(cellCount, 0);
  std::vector<CellTotals> totals(chunkCount(cellCount, Grain));
  forEachChunk(cellCount, Grain, progress, [&](std::size_t chunk, std::size_t begin, std::size_t end) {
    glm::dvec3 vertices[8];
    CellTotals& t = totals[chunk];
    for (std::size_t c = begin; c < end; ++c)
    {
      const CellShape shape = mesh.cellShapes[c];
      const std::int32_t* ids = mesh.cellVertices(c);
      for (int i = 0; i < vertexCount(shape); ++i)
      {
        vertices[i] = mesh.points[ids[i]];
      }
      const double volume = signedCellVolume(shape, vertices);
      const double length = cellLengthScale(shape, vertices);
      if (!(std::abs(volume) > 1e-12 * length * length * length))
      {
        ++t.dropped;
        continue;
      }
      flags[c] = CellRendered | (volume < 0.0 ? CellInverted : 0);
      t.inverted += volume < 0.0 ? 1 : 0;
      t.volume += std::abs(volume);
    }
  });
  for (const CellTotals& t : totals) // in chunk order: the same sum on every machine
  {
    set.statistics.degenerateCellsDropped += t.dropped;
    set.statistics.invertedCellsReoriented += t.inverted;
    set.statistics.renderedVolume += t.volume;
  }
  set.cellRendered.resize(cellCount);
  std::transform(flags.begin(), flags.end(), set.cellRendered.begin(),
    [](std::uint8_t f) { return static_cast<std::uint8_t>(f & CellRendered); });
  return flags;
}

// 2. The face records of the rendered cells, bucketed by their face's smallest vertex id (a
// counting sort: two faces can only be equal within one bucket, so matching needs no hash table
// and no global sort). records[offsets[v] .. offsets[v + 1]) is vertex v's bucket.
struct FaceBuckets
{
  BuildArray<std::size_t> offsets;
  BuildArray<FaceRecord> records;
};

std::uint32_t smallestFaceVertex(const std::int32_t* ids, const CellFaceTable& table, int f)
{
  std::int32_t smallest = ids[table.faces[f][0]];
  for (int k = 1; k < table.faceSize[f]; ++k)
  {
    smallest = std::min(smallest, ids[table.faces[f][k]]);
  }
  return static_cast<std::uint32_t>(smallest);
}

FaceBuckets bucketFaces(const Mesh& mesh, const std::vector<std::uint8_t>& flags, const BuildProgress& progress)
{
  const std::size_t cellCount = mesh.cellCount();
  std::vector<std::atomic<std::uint32_t>> fill(mesh.pointCount());
  for (std::atomic<std::uint32_t>& f : fill)
  {
    f.store(0, std::memory_order_relaxed);
  }
  auto forEachFace = [&](const BuildProgress& pass, auto&& visit) {
    forEachChunk(cellCount, Grain, pass, [&](std::size_t, std::size_t begin, std::size_t end) {
      for (std::size_t c = begin; c < end; ++c)
      {
        if (flags[c] & CellRendered)
        {
          const CellFaceTable& table = cellFaceTable(mesh.cellShapes[c]);
          const std::int32_t* ids = mesh.cellVertices(c);
          for (int f = 0; f < table.faceCount; ++f)
          {
            visit(smallestFaceVertex(ids, table, f), faceRecord(c, f));
          }
        }
      }
    });
  };
  forEachFace(progress.part(0.0, 0.4), [&](std::uint32_t vertex, FaceRecord) {
    fill[vertex].fetch_add(1, std::memory_order_relaxed);
  });
  FaceBuckets buckets;
  buckets.offsets.resize(mesh.pointCount() + 1);
  buckets.offsets[0] = 0;
  for (std::size_t v = 0; v < mesh.pointCount(); ++v)
  {
    buckets.offsets[v + 1] = buckets.offsets[v] + fill[v].exchange(0, std::memory_order_relaxed);
  }
  buckets.records.resize(buckets.offsets.back());
  // The order within a bucket depends on the threads; matching sorts each bucket first.
  forEachFace(progress.part(0.4, 1.0), [&](std::uint32_t vertex, FaceRecord record) {
    buckets.records[buckets.offsets[vertex] + fill[vertex].fetch_add(1, std::memory_order_relaxed)] = record;
  });
  return buckets;
}

// A face found by matching, before it gets its place in the face set.
struct MatchedFace
{
  FaceRecord inner; // the record of the cell with the smallest id
  std::int32_t outerCell; // -1 on the boundary
  std::uint8_t outerFace; // the outer cell's local face
  std::uint8_t folded;
  // Bit k - 1: fan triangle k (fanTriangle) has a non-zero area and is kept; a zero-area triangle
  // (a collapsed quad corner) is left out, no ray can cross it.
  std::uint8_t keptTriangles;
};

// Per chunk of vertices: the faces whose smallest vertex lies in it, and what they count.
struct MatchedChunk
{
  std::vector<MatchedFace> faces;
  std::size_t triangles = 0, boundary = 0, interior = 0, nonManifold = 0;
  std::size_t singleTriangleFaces = 0; // faces that are one triangle
  std::vector<std::uint32_t> foldedFaces; // indices into `faces` of the folded ones
};

// Matches the records of one bucket: equal keys are one face, the cell of smallest id inside.
void matchBucket(const Mesh& mesh, const std::vector<std::uint8_t>& flags, FaceRecord* begin,
  FaceRecord* end, std::vector<std::pair<FaceKey, FaceRecord>>& keyed, MatchedChunk& out)
{
  keyed.clear();
  for (FaceRecord* r = begin; r != end; ++r)
  {
    keyed.emplace_back(faceKey(mesh, *r), *r);
  }
  std::sort(keyed.begin(), keyed.end());
  for (std::size_t first = 0; first < keyed.size();)
  {
    std::size_t last = first + 1;
    while (last < keyed.size() && keyed[last].first == keyed[first].first)
    {
      ++last;
    }
    MatchedFace face{ keyed[first].second, -1, 0, 0, 0 };
    std::int32_t vertices[4];
    const int n = outwardVertices(mesh, flags, face.inner, vertices);
    const int fan = fanStart(vertices, n);
    std::size_t triangles = 0;
    for (int k = 1; k + 1 < n; ++k)
    {
      if (glm::length(triangleNormal(mesh, fanTriangle(vertices, n, fan, k))) > 0.0)
      {
        face.keptTriangles |= static_cast<std::uint8_t>(1u << (k - 1));
        ++triangles;
      }
    }
    out.triangles += triangles;
    out.singleTriangleFaces += triangles == 1 ? 1 : 0;
    if (last - first >= 2)
    {
      const FaceRecord outer = keyed[first + 1].second;
      face.outerCell = recordCell(outer);
      face.outerFace = static_cast<std::uint8_t>(recordFace(outer));
      // The outer cell normally winds the face the other way round; the same way means the two
      // cells lie on the same side of it.
      std::int32_t other[4];
      outwardVertices(mesh, flags, outer, other);
      face.folded = sameCyclicOrder(vertices, other, n) ? 1 : 0;
      if (face.folded)
      {
        out.foldedFaces.push_back(static_cast<std::uint32_t>(out.faces.size()));
      }
      out.nonManifold += last - first > 2 ? 1 : 0; // a third cell is ignored
    }
    (face.outerCell < 0 ? out.boundary : out.interior) += 1;
    out.faces.push_back(face);
    first = last;
  }
}

std::vector<MatchedChunk> matchFaces(const Mesh& mesh, const std::vector<std::uint8_t>& flags,
  FaceBuckets& buckets, const BuildProgress& progress)
{
  const std::size_t pointCount = mesh.pointCount();
  // Vertex chunks a quarter of the cell chunks: a vertex has about four faces of smallest id.
  constexpr std::size_t VertexGrain = Grain / 4;
  std::vector<MatchedChunk> chunks(chunkCount(pointCount, VertexGrain));
  forEachChunk(pointCount, VertexGrain, progress, [&](std::size_t chunk, std::size_t begin, std::size_t end) {
    std::vector<std::pair<FaceKey, FaceRecord>> keyed;
    MatchedChunk& out = chunks[chunk];
    out.faces.reserve(buckets.offsets[end] - buckets.offsets[begin]);
    for (std::size_t v = begin; v < end; ++v)
    {
      matchBucket(mesh, flags, buckets.records.data() + buckets.offsets[v],
        buckets.records.data() + buckets.offsets[v + 1], keyed, out);
    }
    // No shrink_to_fit: it would copy; the reserved tail is never touched, so never resident.
  });
  return chunks;
}

// 3. The face set's arrays: faces in chunk order, their triangles, each cell's faces.

// Where each cell's faces go in cellFaces: at a fixed stride where every cell is rendered and of
// one shape, the offsets then staying implicit (FaceSet::cellFaceRange); else at offsets.
void placeCellFaces(const Mesh& mesh, const std::vector<std::uint8_t>& flags, FaceSet& set)
{
  const std::size_t cellCount = mesh.cellCount();
  const int stride = cellCount > 0 ? cellFaceTable(mesh.cellShapes[0]).faceCount : 0;
  bool uniform = true;
  for (std::size_t c = 0; c < cellCount && uniform; ++c)
  {
    uniform = (flags[c] & CellRendered) && cellFaceTable(mesh.cellShapes[c]).faceCount == stride;
  }
  std::size_t entries = 0;
  if (uniform)
  {
    set.cellFaceStride = static_cast<std::uint32_t>(stride);
    entries = cellCount * static_cast<std::size_t>(stride);
  }
  else
  {
    set.cellFaceOffsets.resize(cellCount + 1);
    set.cellFaceOffsets[0] = 0;
    for (std::size_t c = 0; c < cellCount; ++c)
    {
      const int faces = flags[c] & CellRendered ? cellFaceTable(mesh.cellShapes[c]).faceCount : 0;
      entries += static_cast<std::size_t>(faces);
      set.cellFaceOffsets[c + 1] = static_cast<std::uint32_t>(entries);
    }
  }
  if (entries > static_cast<std::size_t>(std::numeric_limits<std::uint32_t>::max()))
  {
    throw std::length_error("the mesh's cells have " + std::to_string(entries) +
      " faces; the renderer takes up to 2^32 - 1 per piece (split it, e.g. across MPI ranks)");
  }
  // Slots of a third cell on a non-manifold face stay NoFace until compactCellFaces.
  set.cellFaces.assign(entries, NoFace);
}

// Sums the chunks' counts into the statistics; returns where each chunk's faces and triangles
// begin (one more entry: the totals).
std::pair<std::vector<std::size_t>, std::vector<std::size_t>> chunkBases(
  const std::vector<MatchedChunk>& chunks, FaceSetStatistics& s, std::size_t& singleTriangleFaces)
{
  std::vector<std::size_t> faceBase(chunks.size() + 1, 0), triangleBase(chunks.size() + 1, 0);
  singleTriangleFaces = 0;
  for (std::size_t i = 0; i < chunks.size(); ++i)
  {
    singleTriangleFaces += chunks[i].singleTriangleFaces;
    faceBase[i + 1] = faceBase[i] + chunks[i].faces.size();
    triangleBase[i + 1] = triangleBase[i] + chunks[i].triangles;
    s.boundaryFaces += chunks[i].boundary;
    s.interiorFaces += chunks[i].interior;
    s.nonManifoldFaces += chunks[i].nonManifold;
    s.foldedFaces += chunks[i].foldedFaces.size();
  }
  if (faceBase.back() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
  {
    // Face ids carry their orientation in their sign (FaceSet::cellFaces).
    throw std::length_error("the mesh has " + std::to_string(faceBase.back()) +
      " faces; the renderer takes up to 2^31 - 1 per piece (split it, e.g. across MPI ranks)");
  }
  return { std::move(faceBase), std::move(triangleBase) };
}

// The folded faces' bits (FaceSet::folded), set serially: chunks would share words.
void markFoldedFaces(const std::vector<MatchedChunk>& chunks, const std::vector<std::size_t>& faceBase, FaceSet& set)
{
  if (set.statistics.foldedFaces == 0)
  {
    return;
  }
  set.foldedFaceBits.assign((faceBase.back() + 63) / 64, 0);
  for (std::size_t i = 0; i < chunks.size(); ++i)
  {
    for (const std::uint32_t local : chunks[i].foldedFaces)
    {
      const std::size_t f = faceBase[i] + local;
      set.foldedFaceBits[f >> 6] |= std::uint64_t(1) << (f & 63);
    }
  }
}

void assembleFaces(const Mesh& mesh, const std::vector<std::uint8_t>& flags,
  std::vector<MatchedChunk>& chunks, FaceSet& set, const BuildProgress& progress)
{
  placeCellFaces(mesh, flags, set);
  std::size_t singleTriangleFaces = 0;
  // Named references, not a structured binding: C++17 lambdas cannot capture those (clang).
  const auto bases = chunkBases(chunks, set.statistics, singleTriangleFaces);
  const std::vector<std::size_t>& faceBase = bases.first;
  const std::vector<std::size_t>& triangleBase = bases.second;
  markFoldedFaces(chunks, faceBase, set);
  set.faces.resize(faceBase.back());
  set.triangles.resize(triangleBase.back());
  // Every face one triangle: triangle t is face t's (faces and triangles come in the same order),
  // and the maps stay empty (FaceSet::triangleRange, faceOfTriangle).
  const bool identity = singleTriangleFaces == faceBase.back() && triangleBase.back() == faceBase.back();
  if (!identity)
  {
    set.triangleFace.resize(triangleBase.back());
    set.faceTriangleOffsets.resize(faceBase.back() + 1);
    set.faceTriangleOffsets.back() = static_cast<std::uint32_t>(triangleBase.back());
  }
  forEachChunk(chunks.size(), 1, progress, [&](std::size_t chunk, std::size_t, std::size_t) {
    std::size_t t = triangleBase[chunk];
    for (std::size_t i = 0; i < chunks[chunk].faces.size(); ++i)
    {
      const MatchedFace& matched = chunks[chunk].faces[i];
      const std::size_t f = faceBase[chunk] + i;
      std::int32_t vertices[4];
      const int n = outwardVertices(mesh, flags, matched.inner, vertices);
      const int fan = fanStart(vertices, n);
      Face& face = set.faces[f];
      face.innerCell = recordCell(matched.inner);
      face.outerCell = matched.outerCell;
      if (!identity)
      {
        set.faceTriangleOffsets[f] = static_cast<std::uint32_t>(t);
      }
      for (int k = 1; k + 1 < n; ++k)
      {
        if (matched.keptTriangles & (1u << (k - 1)))
        {
          set.triangles[t] = fanTriangle(vertices, n, fan, k);
          if (!identity)
          {
            set.triangleFace[t] = static_cast<std::uint32_t>(f);
          }
          ++t;
        }
      }
      const std::int32_t id = static_cast<std::int32_t>(f);
      set.cellFaces[set.cellFaceRange(face.innerCell).begin + recordFace(matched.inner)] = id; // out of it
      if (face.outerCell >= 0)
      {
        set.cellFaces[set.cellFaceRange(face.outerCell).begin + matched.outerFace] = matched.folded ? id : ~id;
      }
    }
    chunks[chunk].faces = std::vector<MatchedFace>();
  });
}

// A cell on a non-manifold face beyond the first two does not have that face: its slot is
// removed from its list.
void compactCellFaces(FaceSet& set)
{
  if (set.cellFaceOffsets.empty())
  {
    // The cells no longer all have their faces: the offsets become explicit.
    const std::size_t cellCount = set.cellFaces.size() / set.cellFaceStride;
    set.cellFaceOffsets.resize(cellCount + 1);
    for (std::size_t c = 0; c <= cellCount; ++c)
    {
      set.cellFaceOffsets[c] = static_cast<std::uint32_t>(c * set.cellFaceStride);
    }
    set.cellFaceStride = 0;
  }
  std::size_t kept = 0;
  for (std::size_t c = 0; c + 1 < set.cellFaceOffsets.size(); ++c)
  {
    const std::size_t begin = set.cellFaceOffsets[c], end = set.cellFaceOffsets[c + 1];
    set.cellFaceOffsets[c] = static_cast<std::uint32_t>(kept);
    for (std::size_t k = begin; k < end; ++k)
    {
      if (set.cellFaces[k] != NoFace)
      {
        set.cellFaces[kept++] = set.cellFaces[k];
      }
    }
  }
  set.cellFaceOffsets.back() = static_cast<std::uint32_t>(kept);
  set.cellFaces.resize(kept);
}

// 4. Each cell's form (FaceSet::CellForm), against the triangles' planes in double precision. A
// vertex may stand beyond a plane by the traversal's face tolerance, 1e-6 of the mesh's diagonal
// (MeshGeometry::faceTolerance): what float32 point coordinates round to (6e-8 of their
// magnitude) is far below it, so the planar faces of a mesh stored in float still count as
// planar, while a warp the traversal could see is not forgiven. A cell that is not convex is
// star-shaped where its centroid lies inside every triangle's plane by more than that tolerance.
FaceSet::CellForm cellForm(const Mesh& mesh, const FaceSet& set, std::size_t c, double planarTolerance)
{
  const std::int32_t* ids = mesh.cellVertices(c);
  const int n = vertexCount(mesh.cellShapes[c]);
  glm::dvec3 vertices[8], centroid(0.0);
  for (int i = 0; i < n; ++i)
  {
    vertices[i] = mesh.points[ids[i]];
    centroid += vertices[i] / static_cast<double>(n);
  }
  bool convex = true, starShaped = true;
  const IndexRange entries = set.cellFaceRange(c);
  for (std::uint32_t k = entries.begin; k < entries.end && (convex || starShaped); ++k)
  {
    const std::uint32_t f = set.cellFace(k);
    starShaped = starShaped && !set.folded(f);
    const IndexRange triangles = set.triangleRange(f);
    for (std::uint32_t t = triangles.begin; t < triangles.end; ++t)
    {
      const glm::dvec3& a = mesh.points[set.triangles[t].x];
      const glm::dvec3 normal = set.cellFaceOutward(k) * glm::normalize(triangleNormal(mesh, set.triangles[t]));
      for (int i = 0; i < n && convex; ++i)
      {
        convex = glm::dot(normal, vertices[i] - a) <= planarTolerance;
      }
      starShaped = starShaped && glm::dot(normal, centroid - a) < -planarTolerance;
    }
  }
  if (convex && mesh.cellShapes[c] == CellShape::Tetrahedron)
  {
    // All four faces (a face dropped by compactCellFaces would shift the local face order
    // exitTetrahedron relies on).
    if (entries.end - entries.begin != 4)
    {
      return FaceSet::CellConvex;
    }
    return signedCellVolume(CellShape::Tetrahedron, vertices) > 0.0 ? FaceSet::CellTetrahedron
                                                                    : FaceSet::CellTetrahedronInverted;
  }
  if (convex)
  {
    return FaceSet::CellConvex;
  }
  // A folded corner may put the cell's faces into its neighbours' (can.vtu's deformed
  // hexahedra): the first face crossed is then not where the cell ends. A scaled Jacobian of
  // 1e-6 stands for "not flat", as the planar tolerance does for planes.
  const bool allFaces = entries.end - entries.begin == static_cast<std::uint32_t>(cellFaceTable(mesh.cellShapes[c]).faceCount);
  return starShaped && allFaces && cornersAgree(mesh.cellShapes[c], vertices, 1e-6) ? FaceSet::CellStarShaped
                                                                                    : FaceSet::CellNotWalkable;
}

void classifyCellForms(const Mesh& mesh, FaceSet& set, const BuildProgress& progress)
{
  const double planarTolerance = 1e-6 * mesh.diagonal();
  const std::size_t cellCount = mesh.cellCount();
  set.cellForm.resize(cellCount);
  forEachChunk(cellCount, Grain, progress, [&](std::size_t, std::size_t begin, std::size_t end) {
    for (std::size_t c = begin; c < end; ++c)
    {
      set.cellForm[c] = set.cellRendered[c] ? cellForm(mesh, set, c, planarTolerance) : FaceSet::CellNotWalkable;
    }
  });
}

// What the FaceSet's arrays hold, in bytes.
std::size_t faceSetBytes(const FaceSet& set)
{
  return set.faces.size() * sizeof(Face) + set.triangles.size() * sizeof(glm::u32vec3) +
    set.faceTriangleOffsets.size() * sizeof(std::uint32_t) + set.triangleFace.size() * sizeof(std::uint32_t) +
    set.cellFaceOffsets.size() * sizeof(std::uint32_t) + set.cellFaces.size() * sizeof(std::int32_t) +
    set.foldedFaceBits.size() * sizeof(std::uint64_t) + set.cellRendered.size() + set.cellForm.size();
}

} // namespace

FaceSet FaceSet::build(const Mesh& mesh, const BuildProgress& progress)
{
  // The steps' shares of the build's time, measured with `sq-render --progress` on a generated
  // 1M-cell tetrahedral mesh.
  constexpr double ClassifyEnd = 0.15, BucketEnd = 0.4, MatchEnd = 0.75, AssembleEnd = 0.9;
  FaceSet set;
  set.statistics.inputCells = mesh.cellCount();
  const std::vector<std::uint8_t> flags = classifyCells(mesh, set, progress.part(0.0, ClassifyEnd));
  std::vector<MatchedChunk> matched;
  {
    FaceBuckets buckets = bucketFaces(mesh, flags, progress.part(ClassifyEnd, BucketEnd));
    matched = matchFaces(mesh, flags, buckets, progress.part(BucketEnd, MatchEnd));
  }
  assembleFaces(mesh, flags, matched, set, progress.part(MatchEnd, AssembleEnd));
  if (set.statistics.nonManifoldFaces > 0)
  {
    compactCellFaces(set);
  }
  classifyCellForms(mesh, set, progress.part(AssembleEnd, 1.0));
  set.statistics.bytes = faceSetBytes(set);
  return set;
}
} // namespace sq
