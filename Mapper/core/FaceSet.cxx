#include "FaceSet.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

#include "CellGeometry.h"

namespace sq
{

namespace
{

constexpr std::uint32_t NoVertex = std::numeric_limits<std::uint32_t>::max();

// One face as seen from one cell. Faces of different cells are matched by sorting these
// records on `key` (the sorted global vertex ids), which keeps the build deterministic and
// memory-bounded: no hash table.
struct FaceRecord
{
  std::array<std::uint32_t, 4> key;
  std::int32_t cell;
  std::uint8_t localFace;
  std::uint8_t reversed; // the cell is inverted: its table face order points inwards

  bool operator<(const FaceRecord& other) const
  {
    return key != other.key ? key < other.key : cell < other.cell;
  }
};

// The face's global vertex ids as seen from `record`'s cell, wound outwards from that cell.
int outwardVertices(const Mesh& mesh, const FaceRecord& record, std::int32_t* out)
{
  const CellShape shape = mesh.cellShapes[record.cell];
  const CellFaceTable& table = cellFaceTable(shape);
  const std::int32_t* ids = mesh.cellVertices(record.cell);
  const int size = table.faceSize[record.localFace];
  for (int k = 0; k < size; ++k)
  {
    const int local = table.faces[record.localFace][record.reversed ? size - 1 - k : k];
    out[k] = ids[local];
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

// Where a cell's faces are listed: one entry per (cell, face), with the orientation.
struct CellFace
{
  std::uint32_t cell;
  std::uint32_t face;
  std::int8_t outward;
};

// 1. Classify cells (dropped, inverted, rendered), one record per face of each rendered cell.
std::vector<FaceRecord> faceRecords(const Mesh& mesh, FaceSet& set, const BuildProgress& progress)
{
  const std::size_t cellCount = mesh.cellCount();
  std::vector<FaceRecord> records;
  records.reserve(cellCount * 5);
  glm::dvec3 vertices[8];
  for (std::size_t c = 0; c < cellCount; ++c)
  {
    progress.item(c, cellCount);
    const CellShape shape = mesh.cellShapes[c];
    const std::int32_t* ids = mesh.cellVertices(c);
    const int n = vertexCount(shape);
    for (int i = 0; i < n; ++i)
    {
      vertices[i] = mesh.points[ids[i]];
    }
    const double volume = signedCellVolume(shape, vertices);
    const double length = cellLengthScale(shape, vertices);
    if (!(std::abs(volume) > 1e-12 * length * length * length))
    {
      ++set.statistics.degenerateCellsDropped;
      continue;
    }
    const bool inverted = volume < 0.0;
    set.statistics.invertedCellsReoriented += inverted ? 1 : 0;
    set.cellRendered[c] = 1;
    set.statistics.renderedVolume += std::abs(volume);

    const CellFaceTable& table = cellFaceTable(shape);
    for (int f = 0; f < table.faceCount; ++f)
    {
      FaceRecord record;
      record.key = { NoVertex, NoVertex, NoVertex, NoVertex };
      for (int k = 0; k < table.faceSize[f]; ++k)
      {
        record.key[k] = static_cast<std::uint32_t>(ids[table.faces[f][k]]);
      }
      // Unused slots hold NoVertex, the largest id, so they stay last.
      std::sort(record.key.begin(), record.key.end());
      record.cell = static_cast<std::int32_t>(c);
      record.localFace = static_cast<std::uint8_t>(f);
      record.reversed = inverted ? 1 : 0;
      records.push_back(record);
    }
  }
  return records;
}

// 2. Match the records of each face: its inner and outer cell, and each cell's side of it.
std::vector<CellFace> matchFaces(const Mesh& mesh, std::vector<FaceRecord>& records, FaceSet& set,
  std::vector<std::uint32_t>& facesPerCell, const BuildProgress& sorting, const BuildProgress& matching)
{
  std::vector<CellFace> cellFacePairs;
  cellFacePairs.reserve(records.size());
  sorting.report(0.0);
  std::sort(records.begin(), records.end());
  sorting.report(1.0);
  for (std::size_t begin = 0; begin < records.size();)
  {
    if ((set.faces.size() & 0xFFFF) == 0) // a face takes one or two records
    {
      matching.report(static_cast<double>(begin) / static_cast<double>(records.size()));
    }
    std::size_t end = begin + 1;
    while (end < records.size() && records[end].key == records[begin].key)
    {
      ++end;
    }
    Face face{};
    face.vertexCount =
      static_cast<std::uint8_t>(outwardVertices(mesh, records[begin], face.vertices));
    face.innerCell = records[begin].cell;
    face.outerCell = end - begin >= 2 ? records[begin + 1].cell : -1;
    if (end - begin > 2)
    {
      set.statistics.nonManifoldFaces += 1;
    }
    const std::uint32_t faceIndex = static_cast<std::uint32_t>(set.faces.size());
    cellFacePairs.push_back({ static_cast<std::uint32_t>(records[begin].cell), faceIndex, 1 });
    ++facesPerCell[records[begin].cell];
    if (face.outerCell >= 0)
    {
      // The outer cell normally winds the face the other way round; the same way means the two
      // cells lie on the same side of it.
      std::int32_t other[4];
      outwardVertices(mesh, records[begin + 1], other);
      const bool sameWinding = sameCyclicOrder(face.vertices, other, face.vertexCount);
      set.statistics.foldedFaces += sameWinding ? 1 : 0;
      face.folded = sameWinding ? 1 : 0;
      cellFacePairs.push_back(
        { static_cast<std::uint32_t>(face.outerCell), faceIndex, std::int8_t(sameWinding ? 1 : -1) });
      ++facesPerCell[face.outerCell];
    }
    (face.outerCell < 0 ? set.statistics.boundaryFaces : set.statistics.interiorFaces) += 1;
    set.faces.push_back(face);
    begin = end;
  }
  return cellFacePairs;
}

// 3. Triangulate. A quad is split along the diagonal through its smallest global vertex id, a
// choice both of its cells agree on because it depends on the ids alone
// (Documentation/ARCHITECTURE.md, "The face set's orientation").
void triangulate(const Mesh& mesh, FaceSet& set, const BuildProgress& progress)
{
  set.triangles.reserve(set.faces.size() * 2);
  for (std::size_t f = 0; f < set.faces.size(); ++f)
  {
    progress.item(f, set.faces.size());
    Face& face = set.faces[f];
    face.firstTriangle = static_cast<std::uint32_t>(set.triangles.size());
    const int n = face.vertexCount;
    int first = 0;
    if (n == 4)
    {
      for (int k = 1; k < 4; ++k)
      {
        if (face.vertices[k] < face.vertices[first])
        {
          first = k;
        }
      }
    }
    for (int k = 1; k + 1 < n; ++k)
    {
      const std::uint32_t a = static_cast<std::uint32_t>(face.vertices[first]);
      const std::uint32_t b = static_cast<std::uint32_t>(face.vertices[(first + k) % n]);
      const std::uint32_t c = static_cast<std::uint32_t>(face.vertices[(first + k + 1) % n]);
      const glm::dvec3 normal =
        glm::cross(mesh.points[b] - mesh.points[a], mesh.points[c] - mesh.points[a]);
      const double length = glm::length(normal);
      if (!(length > 0.0))
      {
        continue; // zero-area triangle (a collapsed quad corner): no ray can cross it
      }
      set.triangles.emplace_back(a, b, c);
      set.triangleFace.push_back(static_cast<std::uint32_t>(f));
      set.triangleNormals.emplace_back(glm::vec3(normal / length));
    }
    face.triangleCount = static_cast<std::uint8_t>(set.triangles.size() - face.firstTriangle);
  }
}

// 4. The faces of each cell (for walking from cell to cell when a query needs checking).
void listCellFaces(std::size_t cellCount, const std::vector<std::uint32_t>& facesPerCell,
  const std::vector<CellFace>& cellFacePairs, FaceSet& set)
{
  set.cellFaceOffsets.assign(cellCount + 1, 0);
  for (std::size_t c = 0; c < cellCount; ++c)
  {
    set.cellFaceOffsets[c + 1] = set.cellFaceOffsets[c] + facesPerCell[c];
  }
  set.cellFaces.resize(set.cellFaceOffsets.back());
  set.cellFaceOutward.resize(set.cellFaceOffsets.back());
  std::vector<std::uint32_t> fill(set.cellFaceOffsets.begin(), set.cellFaceOffsets.end() - 1);
  for (const CellFace& entry : cellFacePairs)
  {
    set.cellFaceOutward[fill[entry.cell]] = entry.outward;
    set.cellFaces[fill[entry.cell]++] = entry.face;
  }
}

// 5. Convexity, against the triangles' planes in double precision. A vertex may stand beyond a
// plane by the traversal's face tolerance, 1e-6 of the mesh's diagonal (MeshGeometry::
// faceTolerance): what float32 point coordinates round to (6e-8 of their magnitude) is far
// below it, so the planar faces of a mesh stored in float still count as planar, while a warp
// the traversal could see is not forgiven.
void classifyConvexity(const Mesh& mesh, FaceSet& set, const BuildProgress& progress)
{
  const double planarTolerance = 1e-6 * mesh.diagonal();
  const std::size_t cellCount = mesh.cellCount();
  glm::dvec3 vertices[8];
  set.cellConvex.assign(cellCount, 0);
  for (std::size_t c = 0; c < cellCount; ++c)
  {
    progress.item(c, cellCount);
    if (!set.cellRendered[c])
    {
      continue;
    }
    const std::int32_t* ids = mesh.cellVertices(c);
    const int n = vertexCount(mesh.cellShapes[c]);
    for (int i = 0; i < n; ++i)
    {
      vertices[i] = mesh.points[ids[i]];
    }
    bool convex = true;
    for (std::uint32_t k = set.cellFaceOffsets[c]; k < set.cellFaceOffsets[c + 1] && convex; ++k)
    {
      const Face& face = set.faces[set.cellFaces[k]];
      for (std::uint32_t t = face.firstTriangle; t < face.firstTriangle + face.triangleCount && convex; ++t)
      {
        const glm::dvec3& a = mesh.points[set.triangles[t].x];
        const glm::dvec3 normal = static_cast<double>(set.cellFaceOutward[k]) *
          glm::normalize(glm::cross(mesh.points[set.triangles[t].y] - a, mesh.points[set.triangles[t].z] - a));
        for (int i = 0; i < n && convex; ++i)
        {
          convex = glm::dot(normal, vertices[i] - a) <= planarTolerance;
        }
      }
    }
    set.cellConvex[c] = convex ? 1 : 0;
  }
}

// What the FaceSet's arrays hold, in bytes.
std::size_t faceSetBytes(const FaceSet& set)
{
  return set.faces.size() * sizeof(Face) +
  set.triangles.size() * (sizeof(glm::u32vec3) + sizeof(std::uint32_t) + sizeof(glm::vec3)) +
  set.cellFaceOffsets.size() * sizeof(std::uint32_t) +
  set.cellFaces.size() * (sizeof(std::uint32_t) + 1) + set.cellRendered.size() +
  set.cellConvex.size();
}

} // namespace

FaceSet FaceSet::build(const Mesh& mesh, const BuildProgress& progress)
{
  // The steps' shares of the build's time, measured with `sq-render --progress` on a generated
  // 1M-cell tetrahedral mesh (records 17%, sort 29%, matching 32%, triangles 12%, the rest 10%).
  constexpr double RecordsEnd = 0.17, SortEnd = 0.46, MatchEnd = 0.78, TriangulateEnd = 0.9,
                   CellFacesEnd = 0.93;
  FaceSet set;
  const std::size_t cellCount = mesh.cellCount();
  set.statistics.inputCells = cellCount;
  set.cellRendered.assign(cellCount, 0);
  std::vector<FaceRecord> records = faceRecords(mesh, set, progress.part(0.0, RecordsEnd));
  std::vector<std::uint32_t> facesPerCell(cellCount, 0);
  const std::vector<CellFace> cellFacePairs = matchFaces(mesh, records, set, facesPerCell,
    progress.part(RecordsEnd, SortEnd), progress.part(SortEnd, MatchEnd));
  records.clear();
  records.shrink_to_fit();
  triangulate(mesh, set, progress.part(MatchEnd, TriangulateEnd));
  listCellFaces(cellCount, facesPerCell, cellFacePairs, set);
  progress.report(CellFacesEnd);
  classifyConvexity(mesh, set, progress.part(CellFacesEnd, 1.0));
  progress.report(1.0);
  set.statistics.bytes = faceSetBytes(set);
  return set;
}
} // namespace sq
