// What the GPU holds of a scene: the mesh's arrays (points, face triangles, faces, cells,
// connectivity, cell faces; each in chunks where it is larger than one buffer may be) and the
// acceleration structures over the triangles (as many bottom-level structures as their size
// needs, one TLAS instance each), the scalars, the step table, and what adaptive sampling
// (macrocell strides) and exact integration (pre-integration table, transfer-function knots)
// need. Each part is uploaded when what it is made from changed, and only for a frame that uses
// it (Documentation/ARCHITECTURE.md, "The Vulkan core" and "Device limits").
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "Macrocells.h"
#include "MeshGeometry.h"
#include "RenderTypes.h"
#include "SqShared.h"
#include "TransferFunction.h"
#include "VulkanContext.h"

namespace sq::vulkan
{

class Scene
{
public:
  explicit Scene(const Context& context);
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  /// Builds the buffers and acceleration structures of `geometry`.
  /// Reports to `progress`: the host-side arrays, the uploads, the acceleration structures
  /// (one GPU command, reported when done); throws BuildAborted when it says stop.
  void setGeometry(std::shared_ptr<const MeshGeometry> geometry, const BuildProgress& progress);
  void setScalars(std::shared_ptr<const ScalarField> field);
  void setTransferFunction(const TransferFunction& transferFunction);
  /// Frees the geometry's buffers and acceleration structures; setGeometry must come again.
  void releaseGeometry();
  /// Uploads what `request` needs and changed since the last frame (scalars, step table,
  /// macrocell strides, pre-integration table, transfer-function knots).
  void prepare(const RenderRequest& request);

  const MeshGeometry* geometry() const { return geometry_.get(); }
  const ScalarField* field() const { return field_.get(); }
  const TransferFunction* transferFunction() const { return hasTransferFunction_ ? &transferFunction_ : nullptr; }
  /// The scene's fields of FrameParams (the mesh's chunk addresses, triangles per acceleration
  /// structure, step table, macrocell grid, transfer-function table).
  void fillFrameParams(gpu::FrameParams& params) const;
  /// The buffer bound at `binding` (SQ_BINDING_STEP_TABLE, SQ_BINDING_MACROCELLS ...
  /// SQ_BINDING_TRANSFER_INTERVALS, not the frame's own); a 16-byte placeholder where the frame
  /// does not use a feature.
  const Buffer& buffer(std::uint32_t binding, bool adaptive, bool exact) const;
  const VkAccelerationStructureKHR* tlas() const { return tlas_.address(); }
  std::uint32_t shapeMask() const { return shapeMask_; }
  /// SQ_SPEC_TETRAHEDRAL_LAYOUT: the mesh's arrays in the tetrahedral layout (DeviceMesh).
  bool tetrahedralLayout() const { return tetrahedralLayout_; }
  /// SQ_SPEC_CHUNK_BITS: log2 of a chunk's bytes, 0 where every array is one buffer.
  std::uint32_t chunkBits() const { return chunkBits_; }
  VulkanMeshLayout layout() const;
  double buildSeconds() const { return buildSeconds_; }
  /// Device memory of the geometry: the acceleration structures and the mesh's arrays.
  std::uint64_t structureBytes() const { return structureBytes_; }
  /// Of that, the mesh's arrays (the scalars not counted).
  std::uint64_t meshBytes() const { return meshBytes_; }
  int uploads() const { return uploads_; }
  int accelerationStructureBuilds() const { return asBuilds_; }

private:
  /// One of the mesh's arrays (SQ_ARRAY_*): a buffer per chunk.
  struct ChunkedArray
  {
    std::vector<Buffer> chunks;
    std::uint64_t bytes() const;
  };
  /// A host array of the mesh as the device holds it (element bytes, count, the bytes).
  struct HostArray
  {
    const void* data = nullptr;
    std::size_t elementBytes = 0;
    std::size_t count = 0;
    const char* what = "";
    std::uint64_t bytes() const { return static_cast<std::uint64_t>(elementBytes) * count; }
  };
  /// Chooses chunkBits_ for arrays of these sizes; throws naming the mesh, the array and the
  /// limit where one would need more than SQ_MAX_CHUNKS chunks.
  void chooseChunks(const MeshGeometry& geometry, const std::array<HostArray, SQ_ARRAY_COUNT>& arrays);
  /// Throws, naming the mesh and the array, where `array` needs more chunks than the shaders
  /// address in the chunks the mesh's arrays chose (a vec4 of components per point is 4x the
  /// scalars setGeometry planned for).
  void checkChunks(const MeshGeometry& geometry, const HostArray& array) const;
  /// arrays_[array] filled from `source`, in chunks of 2^chunkBits_ bytes (one where chunkBits_ is 0).
  void uploadArray(int array, const HostArray& source, VkBufferUsageFlags extraUsage = 0);
  DeviceObject<VkAccelerationStructureKHR> buildStructure(VkAccelerationStructureTypeKHR type,
    const VkAccelerationStructureGeometryKHR& geometryInfo, std::uint32_t primitiveCount, Buffer& storage);
  void compact(DeviceObject<VkAccelerationStructureKHR>& structure, Buffer& storage);
  VkAccelerationStructureBuildSizesInfoKHR structureSizes(VkAccelerationStructureTypeKHR type,
    const VkAccelerationStructureGeometryKHR& geometryInfo, std::uint32_t primitiveCount) const;
  std::uint32_t trianglesPerStructure(const MeshGeometry& geometry, bool sharedVertices) const;
  void buildStructures(const MeshGeometry& geometry, const BuildProgress& progress);
  void buildInstances();

  const Context& context_;

  // Geometry, with its acceleration structures after the buffers they are built over.
  std::shared_ptr<const MeshGeometry> geometry_;
  std::array<ChunkedArray, SQ_ARRAY_COUNT> arrays_;
  std::uint32_t chunkBits_ = 0;
  std::uint32_t trianglesPerStructure_ = 0;
  std::vector<Buffer> blasBuffers_;
  std::vector<DeviceObject<VkAccelerationStructureKHR>> blases_;
  Buffer tlasBuffer_;
  DeviceObject<VkAccelerationStructureKHR> tlas_;
  double buildSeconds_ = 0.0;
  std::uint64_t structureBytes_ = 0, meshBytes_ = 0;
  int asBuilds_ = 0;
  std::uint32_t shapeMask_ = 0;
  bool tetrahedralLayout_ = false;

  // Scalars (arrays_[SQ_ARRAY_SCALARS]) and transfer function.
  std::shared_ptr<const ScalarField> field_;
  bool scalarsDirty_ = false;
  TransferFunction transferFunction_;
  bool hasTransferFunction_ = false;
  bool tableDirty_ = true;
  double tableStep_ = 0.0;
  Buffer stepTable_;
  float tableRangeMin_ = 0.0f, tableScale_ = 0.0f, tableLast_ = 0.0f;
  StepTable::Stores tableStores_ = StepTable::Stores::Opacity;
  // Multi-component scalars: the layout of the uploaded scalars (a vec4 of components per point
  // or cell), and the component tables' FrameParams (ComponentStepTables).
  bool scalarsAsComponents_ = false;
  gpu::vec4 componentTables_[4] = {};
  gpu::vec4 componentKnots_{ 0.0f }; // exact integration: each component's first knot
  // Adaptive sampling: the macrocells' strides (ranges rebuilt with the scalars, strides with
  // the transfer function: MacrocellCache), uploaded when either changed.
  MacrocellCache macrocellCache_;
  Buffer macrocells_;
  bool macrocellsDirty_ = true;
  gpu::vec4 macrocellLower_{ 0.0f }, macrocellSize_{ 1.0f }, macrocellDims_{ 1.0f };
  // Exact integration: the pre-integration table (uploaded once) and the transfer function's
  // knots (with the transfer function).
  Buffer preIntegration_, transferKnots_, transferIntervals_;
  bool knotsDirty_ = true;
  gpu::vec4 transferParams_{ 0.0f };
  // Bound where a frame does not use a feature's buffer: the kernel of that frame never reads it.
  Buffer placeholder_;
  int uploads_ = 0;
};

} // namespace sq::vulkan
