// What the GPU receives of a mesh and of a camera, made on the host: the mesh's records in one of
// two layouts (Documentation/ARCHITECTURE.md, "The device's layouts"): the general one of
// Shaders/SqShared.h (SQ_ARRAY_*; the connectivity and the cell-face list go as the Mesh and the
// FaceSet hold them), or, where every rendered cell is a tetrahedron, the tetrahedral one of
// Shaders/SqTetrahedralLayout.h; and the ends of the pixel rays in float. The Vulkan core uploads
// them (vulkan/VulkanScene.cxx, VulkanFrame.cxx); the test of the traversal's float path on the
// CPU reads them as the shaders do (Testing/Cxx/TestFloatPath.cxx).
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec4.hpp>

#include "Camera.h"
#include "MeshGeometry.h"
#include "SqShared.h"

namespace sq
{

struct DeviceMesh
{
  /// SQ_SPEC_TETRAHEDRAL_LAYOUT: every rendered cell a tetrahedron with its four faces in VTK's
  /// order, every face one triangle (FaceSet's identity), each face's triangle its inner cell's.
  bool tetrahedralLayout = false;
  std::vector<glm::vec4> points;              ///< SQ_ARRAY_POINTS: local frame, w 1
  std::vector<gpu::TriangleRecord> triangles; ///< SQ_ARRAY_TRIANGLES, general layout: the unit normal in float
  std::vector<gpu::FaceRecord> faces;         ///< SQ_ARRAY_FACES, general layout
  std::vector<glm::uvec2> tetrahedralFaces;   ///< SQ_ARRAY_FACES, tetrahedral layout
  std::vector<glm::uvec4> cells;              ///< SQ_ARRAY_CELLS, either layout
  /// SQ_ARRAY_CELL_FACES of the tetrahedral layout where the face set's list is not four entries
  /// per cell (dropped cells have none): four per cell, a dropped cell's never read. Empty where
  /// it is, and the face set's goes up as it is (cellFaceList).
  BuildArray<std::int32_t> tetrahedralCellFaces;
  std::uint32_t shapeMask = 0;                ///< SQ_SPEC_SHAPES: one bit per shape with rendered cells

  /// SQ_ARRAY_CELL_FACES as uploaded.
  const BuildArray<std::int32_t>& cellFaceList(const FaceSet& faces) const;
};

DeviceMesh deviceMesh(const MeshGeometry& geometry);

/// The pixel rays' end points on the near and far planes, affine in the pixel centre (x, y):
/// corner + x dx + y dy, computed in double and rounded once to float (FrameParams). A float
/// unprojection through the inverse matrix loses the near point where far / near is large (a
/// camera inside the mesh).
struct DevicePixelRays
{
  glm::vec4 nearCorner, nearDx, nearDy, farCorner, farDx, farDy;
};

DevicePixelRays devicePixelRays(const Camera& camera);

} // namespace sq
