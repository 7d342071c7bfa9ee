// What the GPU receives of a mesh and of a camera, made on the host: the mesh's records as
// Shaders/SqShared.h lays them out (SQ_ARRAY_*; the connectivity and the cell-face list go as the
// Mesh and the FaceSet hold them), and the ends of the pixel rays in float. The Vulkan core
// uploads them (vulkan/VulkanScene.cxx, VulkanFrame.cxx); the test of the traversal's float path
// on the CPU reads them as the shaders do (Testing/Cxx/TestFloatPath.cxx).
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
  std::vector<glm::vec4> points;              ///< SQ_ARRAY_POINTS: local frame, w 1
  std::vector<gpu::TriangleRecord> triangles; ///< SQ_ARRAY_TRIANGLES: the unit normal in float
  std::vector<gpu::FaceRecord> faces;         ///< SQ_ARRAY_FACES
  std::vector<glm::uvec4> cells;              ///< SQ_ARRAY_CELLS
  std::uint32_t shapeMask = 0;                ///< SQ_SPEC_SHAPES: one bit per shape with rendered cells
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
