#include "VulkanScene.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "DeviceMesh.h"
#include "PreIntegration.h"

namespace sq::vulkan
{

namespace
{

constexpr VkBufferUsageFlags BuildInput = VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_BUILD_INPUT_READ_ONLY_BIT_KHR;

// log2 of the largest power of two not above `value` (value >= 1).
std::uint32_t floorLog2(std::uint64_t value)
{
  std::uint32_t bits = 0;
  while ((value >> (bits + 1)) != 0)
  {
    ++bits;
  }
  return bits;
}

// The face triangles of one bottom-level structure: float positions with a vec4's stride,
// 32-bit indices (addresses 0 where only the sizes are asked, which ignores them).
VkAccelerationStructureGeometryKHR triangleGeometry(VkDeviceAddress vertices, std::uint32_t maxVertex, VkDeviceAddress indices)
{
  VkAccelerationStructureGeometryKHR geometry{ VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_KHR };
  geometry.geometryType = VK_GEOMETRY_TYPE_TRIANGLES_KHR;
  auto& triangles = geometry.geometry.triangles;
  triangles = { VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_TRIANGLES_DATA_KHR };
  triangles.vertexFormat = VK_FORMAT_R32G32B32_SFLOAT;
  triangles.vertexData.deviceAddress = vertices;
  triangles.vertexStride = sizeof(glm::vec4);
  triangles.maxVertex = maxVertex;
  triangles.indexType = VK_INDEX_TYPE_UINT32;
  triangles.indexData.deviceAddress = indices;
  return geometry;
}

// A build of one structure of `type` over `geometry` with the context's hints (low memory and
// fast tracing, or fast tracing alone); a bottom-level one may be compacted after its build
// (Scene::compact).
VkAccelerationStructureBuildGeometryInfoKHR buildInfo(VkAccelerationStructureTypeKHR type,
  const VkAccelerationStructureGeometryKHR& geometry, VkBuildAccelerationStructureFlagsKHR hints)
{
  VkAccelerationStructureBuildGeometryInfoKHR build{
    VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_BUILD_GEOMETRY_INFO_KHR
  };
  build.type = type;
  build.flags = hints |
    (type == VK_ACCELERATION_STRUCTURE_TYPE_BOTTOM_LEVEL_KHR ? VK_BUILD_ACCELERATION_STRUCTURE_ALLOW_COMPACTION_BIT_KHR : 0);
  build.mode = VK_BUILD_ACCELERATION_STRUCTURE_MODE_BUILD_KHR;
  build.geometryCount = 1;
  build.pGeometries = &geometry;
  return build;
}

// "a mesh of N cells (M triangles)", for errors.
std::string describeMesh(const MeshGeometry& geometry)
{
  std::ostringstream text;
  text << "a mesh of " << geometry.mesh.cellCount() << " cells (" << geometry.faces.triangles.size() << " triangles)";
  return text.str();
}

} // namespace

std::uint64_t Scene::ChunkedArray::bytes() const
{
  std::uint64_t total = 0;
  for (const Buffer& chunk : chunks)
  {
    total += chunk.size;
  }
  return total;
}

Scene::Scene(const Context& context)
  : context_(context)
  , placeholder_(context.createBuffer(16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true, "a placeholder"))
{
}

void Scene::releaseGeometry()
{
  context_.waitIdle();
  tlas_.reset();
  tlasBuffer_ = Buffer{};
  blases_.clear();
  blasBuffers_.clear();
  for (ChunkedArray& array : arrays_)
  {
    array.chunks.clear();
  }
  geometry_.reset();
  structureBytes_ = 0;
  meshBytes_ = 0;
}

DeviceObject<VkAccelerationStructureKHR> Scene::buildStructure(VkAccelerationStructureTypeKHR type,
  const VkAccelerationStructureGeometryKHR& geometryInfo, std::uint32_t primitiveCount, Buffer& storage)
{
  const VkAccelerationStructureBuildSizesInfoKHR sizes = structureSizes(type, geometryInfo, primitiveCount);
  const bool bottom = type == VK_ACCELERATION_STRUCTURE_TYPE_BOTTOM_LEVEL_KHR;
  storage = context_.createBuffer(sizes.accelerationStructureSize,
    VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_STORAGE_BIT_KHR, false,
    bottom ? "a bottom-level acceleration structure" : "the top-level acceleration structure");
  VkAccelerationStructureCreateInfoKHR createInfo{ VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_CREATE_INFO_KHR };
  createInfo.buffer = storage.get();
  createInfo.size = sizes.accelerationStructureSize;
  createInfo.type = type;
  const VkDevice device = context_.device();
  VkAccelerationStructureKHR handle = VK_NULL_HANDLE;
  check(context_.createAS(device, &createInfo, nullptr, &handle), "vkCreateAccelerationStructureKHR");
  DeviceObject<VkAccelerationStructureKHR> structure(device, handle, context_.destroyAS);
  const VkDeviceSize alignment =
    std::max<VkDeviceSize>(1, context_.structureProperties().minAccelerationStructureScratchOffsetAlignment);
  const Buffer scratch = context_.createBuffer(sizes.buildScratchSize + alignment, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
    false, "an acceleration structure's build scratch");
  VkAccelerationStructureBuildGeometryInfoKHR build = buildInfo(type, geometryInfo, context_.structureBuildFlags());
  build.dstAccelerationStructure = handle;
  build.scratchData.deviceAddress = (scratch.address + alignment - 1) / alignment * alignment;
  VkAccelerationStructureBuildRangeInfoKHR range{ primitiveCount, 0, 0, 0 };
  const VkAccelerationStructureBuildRangeInfoKHR* ranges = &range;
  context_.submitAndWait([&](VkCommandBuffer commands) { context_.cmdBuildAS(commands, 1, &build, &ranges); });
  if (bottom)
  {
    compact(structure, storage);
  }
  structureBytes_ += storage.size;
  return structure;
}

// The structure copied into storage of its compacted size (the build's size is a bound its
// result need not fill: the driver reports what it used), the original freed. Compaction keeps
// the same triangles and the same hits (vkCmdCopyAccelerationStructureKHR,
// VK_COPY_ACCELERATION_STRUCTURE_MODE_COMPACT_KHR). Copied also where the compacted size is the
// same (lavapipe 25 reports so), so that this path runs in every test on lavapipe too.
void Scene::compact(DeviceObject<VkAccelerationStructureKHR>& structure, Buffer& storage)
{
  const VkDevice device = context_.device();
  VkQueryPoolCreateInfo poolInfo{ VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO };
  poolInfo.queryType = VK_QUERY_TYPE_ACCELERATION_STRUCTURE_COMPACTED_SIZE_KHR;
  poolInfo.queryCount = 1;
  VkQueryPool poolHandle = VK_NULL_HANDLE;
  check(vkCreateQueryPool(device, &poolInfo, nullptr, &poolHandle), "vkCreateQueryPool");
  const DeviceObject<VkQueryPool> pool(device, poolHandle, vkDestroyQueryPool);
  const VkAccelerationStructureKHR built = structure.get();
  context_.submitAndWait([&](VkCommandBuffer commands) {
    vkCmdResetQueryPool(commands, poolHandle, 0, 1);
    context_.cmdWriteASProperties(commands, 1, &built, VK_QUERY_TYPE_ACCELERATION_STRUCTURE_COMPACTED_SIZE_KHR, poolHandle, 0);
  });
  VkDeviceSize compactedSize = 0;
  check(vkGetQueryPoolResults(device, poolHandle, 0, 1, sizeof(compactedSize), &compactedSize, sizeof(compactedSize),
          VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT),
    "vkGetQueryPoolResults");
  if (compactedSize == 0 || compactedSize > storage.size)
  {
    return;
  }
  Buffer compactStorage = context_.createBuffer(compactedSize, VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_STORAGE_BIT_KHR,
    false, "a compacted bottom-level acceleration structure");
  VkAccelerationStructureCreateInfoKHR createInfo{ VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_CREATE_INFO_KHR };
  createInfo.buffer = compactStorage.get();
  createInfo.size = compactedSize;
  createInfo.type = VK_ACCELERATION_STRUCTURE_TYPE_BOTTOM_LEVEL_KHR;
  VkAccelerationStructureKHR handle = VK_NULL_HANDLE;
  check(context_.createAS(device, &createInfo, nullptr, &handle), "vkCreateAccelerationStructureKHR");
  DeviceObject<VkAccelerationStructureKHR> compacted(device, handle, context_.destroyAS);
  VkCopyAccelerationStructureInfoKHR copy{ VK_STRUCTURE_TYPE_COPY_ACCELERATION_STRUCTURE_INFO_KHR };
  copy.src = built;
  copy.dst = handle;
  copy.mode = VK_COPY_ACCELERATION_STRUCTURE_MODE_COMPACT_KHR;
  context_.submitAndWait([&](VkCommandBuffer commands) { context_.cmdCopyAS(commands, &copy); });
  structure = std::move(compacted);
  storage = std::move(compactStorage);
}

VkAccelerationStructureBuildSizesInfoKHR Scene::structureSizes(VkAccelerationStructureTypeKHR type,
  const VkAccelerationStructureGeometryKHR& geometryInfo, std::uint32_t primitiveCount) const
{
  VkAccelerationStructureBuildGeometryInfoKHR build = buildInfo(type, geometryInfo, context_.structureBuildFlags());
  VkAccelerationStructureBuildSizesInfoKHR sizes{ VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_BUILD_SIZES_INFO_KHR };
  context_.getBuildSizes(context_.device(), VK_ACCELERATION_STRUCTURE_BUILD_TYPE_DEVICE_KHR, &build, &primitiveCount, &sizes);
  return sizes;
}

void Scene::chooseChunks(const MeshGeometry& geometry, const std::array<HostArray, SQ_ARRAY_COUNT>& arrays)
{
  const VkDeviceSize limit = context_.bufferLimit();
  chunkBits_ = 0;
  if (std::all_of(arrays.begin(), arrays.end(), [&](const HostArray& a) { return a.bytes() <= limit; }))
  {
    return;
  }
  // The largest power of two one buffer may hold: a whole number of elements of every array
  // (each a power of two, 32 bytes at the most), and the shaders find an element's chunk by a
  // shift.
  chunkBits_ = floorLog2(limit);
  const std::uint64_t chunkBytes = std::uint64_t(1) << chunkBits_;
  for (const HostArray& a : arrays)
  {
    if (chunkBytes < sizeof(gpu::TriangleRecord) || (a.bytes() + chunkBytes - 1) / chunkBytes > SQ_MAX_CHUNKS)
    {
      std::ostringstream message;
      message << describeMesh(geometry) << " needs " << a.bytes() << " bytes of " << a.what
              << ", more than the " << SQ_MAX_CHUNKS << " chunks of " << chunkBytes
              << " bytes the shaders address, and " << context_.describeBufferLimit();
      throw std::runtime_error(message.str());
    }
  }
}

void Scene::checkChunks(const MeshGeometry& geometry, const HostArray& array) const
{
  const std::uint64_t chunkBytes = chunkBits_ > 0 ? std::uint64_t(1) << chunkBits_ : context_.bufferLimit();
  const std::uint64_t chunks = chunkBits_ > 0 ? (array.bytes() + chunkBytes - 1) / chunkBytes : 1;
  if (chunks > SQ_MAX_CHUNKS || (chunkBits_ == 0 && array.bytes() > chunkBytes))
  {
    std::ostringstream message;
    message << describeMesh(geometry) << " needs " << array.bytes() << " bytes of " << array.what << ", more than "
            << (chunkBits_ > 0 ? std::to_string(SQ_MAX_CHUNKS) + " chunks of " + std::to_string(chunkBytes) + " bytes"
                               : "one buffer")
            << " (the mesh's other arrays chose that), and " << context_.describeBufferLimit();
    throw std::runtime_error(message.str());
  }
}

void Scene::uploadArray(int array, const HostArray& source, VkBufferUsageFlags extraUsage)
{
  ChunkedArray& target = arrays_[array];
  target.chunks.clear();
  const std::uint64_t total = source.bytes();
  const std::uint64_t chunk = chunkBits_ > 0 ? std::uint64_t(1) << chunkBits_ : std::max<std::uint64_t>(total, 1);
  const auto* bytes = static_cast<const std::uint8_t*>(source.data);
  for (std::uint64_t begin = 0; begin < total || target.chunks.empty(); begin += chunk)
  {
    const std::uint64_t size = std::min(chunk, total - begin);
    target.chunks.push_back(context_.upload(bytes + begin, size, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | extraUsage, source.what));
  }
}

void Scene::setGeometry(std::shared_ptr<const MeshGeometry> g, const BuildProgress& progress)
{
  releaseGeometry();
  progress.report(0.0);
  const auto start = std::chrono::steady_clock::now();
  const FaceSet& fs = g->faces;
  const Mesh& mesh = g->mesh;

  const DeviceMesh d = deviceMesh(*g);
  shapeMask_ = d.shapeMask;
  tetrahedralLayout_ = d.tetrahedralLayout;
  // Indexed by SQ_ARRAY_*, in the layout DeviceMesh chose (SqShared.h, SqTetrahedralLayout.h).
  // The cell-face list is the face set's own encoding: the face id, or -id - 1 where its normal
  // points into the cell. The scalars come with setScalars, 4 bytes per point or per cell:
  // planned here for the larger of the two counts.
  const BuildArray<std::int32_t>& cellFaces = d.cellFaceList(fs);
  const bool general = !d.tetrahedralLayout;
  const std::array<HostArray, SQ_ARRAY_COUNT> arrays = { {
    { d.points.data(), sizeof(glm::vec4), d.points.size(), "points" },
    { d.triangles.data(), sizeof(gpu::TriangleRecord), d.triangles.size(), "triangle records" },
    general ? HostArray{ d.faces.data(), sizeof(gpu::FaceRecord), d.faces.size(), "face records" }
            : HostArray{ d.tetrahedralFaces.data(), sizeof(glm::uvec2), d.tetrahedralFaces.size(), "face records" },
    { d.cells.data(), sizeof(glm::uvec4), d.cells.size(), "cell records" },
    { mesh.connectivity.data(), sizeof(std::int32_t), general ? mesh.connectivity.size() : 0, "connectivity" },
    { cellFaces.data(), sizeof(std::int32_t), cellFaces.size(), "cell faces" },
    { nullptr, sizeof(float), std::max(mesh.pointCount(), mesh.cellCount()), "scalars" },
  } };
  chooseChunks(*g, arrays); // a mesh past what the shaders address is refused before any upload

  progress.report(0.2);
  try
  {
    for (int a = 0; a < SQ_ARRAY_COUNT; ++a)
    {
      if (a != SQ_ARRAY_SCALARS)
      {
        // The points are the acceleration structures' vertices too where they are one chunk.
        uploadArray(a, arrays[a], a == SQ_ARRAY_POINTS ? BuildInput : 0);
      }
    }
    progress.report(0.4);
    buildStructures(*g, progress.part(0.4, 1.0));
    progress.report(1.0); // a stop here still keeps nothing
  }
  catch (...)
  {
    releaseGeometry();
    throw;
  }
  meshBytes_ = 0;
  for (int a = 0; a < SQ_ARRAY_COUNT; ++a)
  {
    meshBytes_ += a != SQ_ARRAY_SCALARS ? arrays_[a].bytes() : 0;
  }
  structureBytes_ += meshBytes_;
  geometry_ = std::move(g);
  ++asBuilds_;
  const auto stop = std::chrono::steady_clock::now();
  buildSeconds_ = geometry_->faceSetSeconds + std::chrono::duration<double>(stop - start).count();
  scalarsDirty_ = field_ != nullptr; // into this geometry's chunks
  macrocellCache_.geometryOrScalarsChanged();
  macrocellsDirty_ = true;
}

// The triangles of each bottom-level structure: all of them where one structure's storage, build
// scratch, indices and vertices fit in one buffer (and the device's primitive count), else as
// many in each of the fewest structures of equal size that fit: every structure the TLAS holds
// more is one more that a query's ray may enter.
std::uint32_t Scene::trianglesPerStructure(const MeshGeometry& geometry, bool sharedVertices) const
{
  const std::uint64_t triangleCount = geometry.faces.triangles.size(), pointCount = geometry.mesh.pointCount();
  const VkDeviceSize limit = context_.bufferLimit();
  const VkPhysicalDeviceAccelerationStructurePropertiesKHR& properties = context_.structureProperties();
  const VkDeviceSize alignment = std::max<VkDeviceSize>(1, properties.minAccelerationStructureScratchOffsetAlignment);
  // The largest buffer one structure of n triangles needs, and whether the device takes n.
  const auto largestBuffer = [&](std::uint64_t n) {
    const std::uint64_t vertices = sharedVertices ? pointCount : 3 * n;
    const VkAccelerationStructureBuildSizesInfoKHR sizes = structureSizes(VK_ACCELERATION_STRUCTURE_TYPE_BOTTOM_LEVEL_KHR,
      triangleGeometry(0, static_cast<std::uint32_t>(std::max<std::uint64_t>(vertices, 1) - 1), 0),
      static_cast<std::uint32_t>(n));
    return std::max({ sizes.accelerationStructureSize, sizes.buildScratchSize + alignment,
      n * sizeof(glm::u32vec3), sharedVertices ? 0 : vertices * sizeof(glm::vec4) });
  };
  const auto fits = [&](std::uint64_t n) { return n <= properties.maxPrimitiveCount && largestBuffer(n) <= limit; };
  if (fits(triangleCount))
  {
    return static_cast<std::uint32_t>(std::max<std::uint64_t>(triangleCount, 1));
  }
  // From the count the whole's sizes ask for, one more structure at a time (the sizes grow
  // about in proportion to the triangles: a few tries).
  const std::uint64_t most = std::min<std::uint64_t>(triangleCount, properties.maxInstanceCount);
  std::uint64_t count = std::max<std::uint64_t>(2, std::max((largestBuffer(triangleCount) + limit - 1) / limit,
    (triangleCount + properties.maxPrimitiveCount - 1) / std::max<std::uint64_t>(1, properties.maxPrimitiveCount)));
  for (; count <= most; ++count)
  {
    const std::uint64_t n = (triangleCount + count - 1) / count;
    if (fits(n))
    {
      return static_cast<std::uint32_t>(n);
    }
  }
  std::ostringstream message;
  message << describeMesh(geometry) << " needs more bottom-level acceleration structures than "
          << most << " (the device instances at most " << properties.maxInstanceCount << "), and "
          << context_.describeBufferLimit();
  throw std::runtime_error(message.str());
}

// The bottom-level structures over the face triangles (already uploaded), each over the next
// trianglesPerStructure_ of them, and a TLAS with one instance of each.
void Scene::buildStructures(const MeshGeometry& geometry, const BuildProgress& progress)
{
  const FaceSet& fs = geometry.faces;
  const auto triangleCount = static_cast<std::uint32_t>(fs.triangles.size());
  const auto pointCount = static_cast<std::uint32_t>(geometry.mesh.pointCount());
  // The points' one chunk serves as every structure's vertices; where they are in several, each
  // structure gets its own copy of the vertices its triangles use.
  const bool sharedVertices = arrays_[SQ_ARRAY_POINTS].chunks.size() == 1;
  trianglesPerStructure_ = trianglesPerStructure(geometry, sharedVertices);
  const std::uint32_t count = std::max(1u, (triangleCount + trianglesPerStructure_ - 1) / trianglesPerStructure_);
  std::vector<std::uint32_t> ownIndex(sharedVertices ? 0 : pointCount, ~0u); // a point's index among a structure's own
  for (std::uint32_t k = 0; k < count; ++k)
  {
    const std::uint32_t begin = k * trianglesPerStructure_;
    const std::uint32_t end = std::min(triangleCount, begin + trianglesPerStructure_);
    const glm::u32vec3* indices = fs.triangles.data() + begin;
    VkDeviceAddress vertices = arrays_[SQ_ARRAY_POINTS].chunks[0].address;
    std::uint32_t maxVertex = std::max(pointCount, 1u) - 1;
    std::vector<glm::u32vec3> ownIndices;
    std::vector<glm::vec4> ownPoints;
    Buffer vertexBuffer;
    if (!sharedVertices)
    {
      for (std::uint32_t t = begin; t < end; ++t)
      {
        glm::u32vec3 local;
        for (int v = 0; v < 3; ++v)
        {
          const std::uint32_t id = fs.triangles[t][v];
          if (ownIndex[id] == ~0u)
          {
            ownIndex[id] = static_cast<std::uint32_t>(ownPoints.size());
            ownPoints.push_back(glm::vec4(glm::vec3(geometry.mesh.points[id]), 1.0f));
          }
          local[v] = ownIndex[id];
        }
        ownIndices.push_back(local);
      }
      for (std::uint32_t t = begin; t < end; ++t)
      {
        for (int v = 0; v < 3; ++v)
        {
          ownIndex[fs.triangles[t][v]] = ~0u;
        }
      }
      indices = ownIndices.data();
      vertexBuffer = context_.upload(ownPoints.data(), ownPoints.size() * sizeof(glm::vec4), BuildInput,
        "an acceleration structure's vertices");
      vertices = vertexBuffer.address;
      maxVertex = static_cast<std::uint32_t>(std::max<std::size_t>(ownPoints.size(), 1) - 1);
    }
    // The indices are only read by the build: freed once it is done.
    const Buffer indexBuffer = context_.upload(indices, static_cast<VkDeviceSize>(end - begin) * sizeof(glm::u32vec3),
      BuildInput, "an acceleration structure's triangle indices");
    blasBuffers_.emplace_back();
    blases_.push_back(buildStructure(VK_ACCELERATION_STRUCTURE_TYPE_BOTTOM_LEVEL_KHR,
      triangleGeometry(vertices, maxVertex, indexBuffer.address), end - begin, blasBuffers_.back()));
    progress.report(static_cast<double>(k + 1) / (count + 1));
  }
  buildInstances();
}

// The TLAS: one instance of each bottom-level structure, identity transform (the mesh is
// already in its local frame); a hit's instance index says which structure.
void Scene::buildInstances()
{
  std::vector<VkAccelerationStructureInstanceKHR> instances(blases_.size());
  for (std::size_t k = 0; k < blases_.size(); ++k)
  {
    VkAccelerationStructureDeviceAddressInfoKHR addressInfo{
      VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_DEVICE_ADDRESS_INFO_KHR
    };
    addressInfo.accelerationStructure = blases_[k].get();
    VkAccelerationStructureInstanceKHR& instance = instances[k];
    instance = {};
    instance.transform.matrix[0][0] = instance.transform.matrix[1][1] = instance.transform.matrix[2][2] = 1.0f;
    instance.instanceCustomIndex = static_cast<std::uint32_t>(k);
    instance.mask = 0xFF;
    instance.flags = VK_GEOMETRY_INSTANCE_TRIANGLE_FACING_CULL_DISABLE_BIT_KHR;
    instance.accelerationStructureReference = context_.getASAddress(context_.device(), &addressInfo);
  }
  const VkDeviceSize bytes = instances.size() * sizeof(VkAccelerationStructureInstanceKHR);
  const Buffer instanceBuffer = context_.createBuffer(bytes, BuildInput, true, "the acceleration structures' instances");
  std::memcpy(instanceBuffer.mapped, instances.data(), bytes);
  VkAccelerationStructureGeometryKHR instanceGeometry{ VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_KHR };
  instanceGeometry.geometryType = VK_GEOMETRY_TYPE_INSTANCES_KHR;
  instanceGeometry.geometry.instances = { VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_INSTANCES_DATA_KHR };
  instanceGeometry.geometry.instances.data.deviceAddress = instanceBuffer.address;
  tlas_ = buildStructure(VK_ACCELERATION_STRUCTURE_TYPE_TOP_LEVEL_KHR, instanceGeometry,
    static_cast<std::uint32_t>(instances.size()), tlasBuffer_);
}

VulkanMeshLayout Scene::layout() const
{
  VulkanMeshLayout layout;
  layout.chunkBytes = chunkBits_ > 0 ? std::uint64_t(1) << chunkBits_ : 0;
  for (int a = 0; a < SQ_ARRAY_COUNT; ++a)
  {
    layout.mostChunks = std::max(layout.mostChunks, static_cast<std::uint32_t>(arrays_[a].chunks.size()));
  }
  layout.accelerationStructures = static_cast<std::uint32_t>(blases_.size());
  layout.bufferLimit = context_.bufferLimit();
  return layout;
}

void Scene::setScalars(std::shared_ptr<const ScalarField> field)
{
  field_ = std::move(field);
  scalarsDirty_ = true;
  macrocellCache_.geometryOrScalarsChanged();
  macrocellsDirty_ = true;
}

void Scene::setTransferFunction(const TransferFunction& transferFunction)
{
  transferFunction_ = transferFunction;
  hasTransferFunction_ = true;
  tableDirty_ = true;
  macrocellCache_.transferFunctionChanged();
  macrocellsDirty_ = true;
  knotsDirty_ = true;
}

void Scene::prepare(const RenderRequest& request)
{
  // Scalars and the step table go up only when they changed.
  // Multi-component scalars go up as a vec4 of components per point or cell (SQ_ARRAY_SCALARS).
  const bool multi = transferFunction_.mix != ComponentMix::One;
  if (scalarsDirty_ || scalarsAsComponents_ != multi)
  {
    context_.waitIdle(); // the last frame's chunks are freed before their successors are allocated
    const HostArray scalars = multi
      ? HostArray{ field_->components.data(), sizeof(glm::vec4), field_->components.size(), "scalar components" }
      : HostArray{ field_->values.data(), sizeof(float), field_->values.size(), "scalars" };
    checkChunks(*geometry_, scalars);
    uploadArray(SQ_ARRAY_SCALARS, scalars);
    scalarsDirty_ = false;
    scalarsAsComponents_ = multi;
    ++uploads_;
  }
  const bool adaptive = request.sampling == Sampling::Adaptive;
  const bool exact = request.integration == Integration::Exact;
  // The component tables hold optical depths, as adaptive sampling's table.
  const StepTable::Stores stores =
    adaptive || multi ? StepTable::Stores::OpticalDepth : StepTable::Stores::Opacity;
  if (tableDirty_ || tableStep_ != request.step || tableStores_ != stores)
  {
    std::vector<glm::vec4> entries;
    if (multi)
    {
      const ComponentStepTables tables(transferFunction_, request.step);
      entries = tables.entries();
      for (int j = 0; j < 4; ++j)
      {
        componentTables_[j] = tables.range(j);
      }
    }
    else
    {
      const StepTable table(transferFunction_, request.step, stores);
      entries = table.entries();
      tableRangeMin_ = static_cast<float>(table.rangeMin());
      tableScale_ = static_cast<float>(table.scale());
      tableLast_ = static_cast<float>(table.entries().size() - 1);
    }
    tableStores_ = stores;
    context_.waitIdle();
    stepTable_ = Buffer{}; // freed before its successor is allocated
    stepTable_ = context_.upload(entries.data(), entries.size() * sizeof(glm::vec4), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
      "the step table");
    tableStep_ = request.step;
    tableDirty_ = false;
    ++uploads_;
  }
  if (adaptive && macrocellsDirty_)
  {
    const MacrocellGrid& grid = macrocellCache_.update(*geometry_, *field_, transferFunction_);
    const std::vector<std::uint32_t> strides(grid.strides.begin(), grid.strides.end());
    context_.waitIdle();
    macrocells_ = Buffer{}; // freed before its successor is allocated
    macrocells_ = context_.upload(strides.data(), strides.size() * sizeof(std::uint32_t),
      VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "the macrocells' strides");
    macrocellLower_ = gpu::vec4(glm::vec3(grid.lower), 0.0f);
    macrocellSize_ = gpu::vec4(glm::vec3(grid.size), 0.0f);
    macrocellDims_ = gpu::vec4(glm::vec3(grid.dims), 0.0f);
    macrocellsDirty_ = false;
  }
  if (exact && !preIntegration_)
  {
    const std::vector<float>& values = PreIntegrationTable::instance().values();
    preIntegration_ = context_.upload(values.data(), values.size() * sizeof(float), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
      "the pre-integration table");
  }
  if (exact && knotsDirty_)
  {
    const PiecewiseLinearTransfer transfer(transferFunction_);
    // Multi-component scalars: every component's knots and intervals, one after the other.
    std::optional<ComponentTransfers> components;
    if (multi)
    {
      components.emplace(transferFunction_);
      componentKnots_ = gpu::vec4(components->knotFirst());
    }
    const std::vector<gpu::TransferKnot>& knots = multi ? components->knots() : transfer.knots();
    const std::vector<int>& intervals = multi ? components->intervals() : transfer.intervalOfEntry();
    context_.waitIdle();
    transferKnots_ = Buffer{}; // freed before their successors are allocated
    transferIntervals_ = Buffer{};
    transferKnots_ = context_.upload(knots.data(), knots.size() * sizeof(gpu::TransferKnot),
      VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "the transfer function's knots");
    transferIntervals_ = context_.upload(intervals.data(), intervals.size() * sizeof(int),
      VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "the transfer function's intervals");
    transferParams_ = gpu::vec4(static_cast<float>(transfer.rangeMin()), static_cast<float>(transfer.scale()),
      transfer.last(), static_cast<float>(transfer.scalarTolerance()));
    knotsDirty_ = false;
  }
}

void Scene::fillFrameParams(gpu::FrameParams& params) const
{
  for (int a = 0; a < SQ_ARRAY_COUNT; ++a)
  {
    for (std::size_t c = 0; c < arrays_[a].chunks.size(); ++c)
    {
      const VkDeviceAddress address = arrays_[a].chunks[c].address;
      const std::size_t slot = static_cast<std::size_t>(a) * SQ_MAX_CHUNKS + c;
      gpu::uvec4& pair = params.meshChunks[slot / 2];
      pair[static_cast<int>(slot % 2) * 2] = static_cast<gpu::uint>(address);
      pair[static_cast<int>(slot % 2) * 2 + 1] = static_cast<gpu::uint>(address >> 32);
    }
  }
  params.structures = gpu::uvec4(trianglesPerStructure_, 0u, 0u, 0u);
  params.tableScalarMin = tableRangeMin_;
  params.tableEntriesPerUnit = tableScale_;
  params.tableLastEntry = tableLast_;
  params.macrocellLower = macrocellLower_;
  params.macrocellSize = macrocellSize_;
  params.macrocellDims = macrocellDims_;
  params.transferScalarMin = transferParams_.x;
  params.transferEntriesPerUnit = transferParams_.y;
  params.transferLastEntry = transferParams_.z;
  params.curvedSegmentTolerance = transferParams_.w;
  for (int j = 0; j < 4; ++j)
  {
    params.componentTables[j] = componentTables_[j];
  }
  params.componentWeights = transferFunction_.weights;
  params.componentKnots = componentKnots_;
  params.componentMix = gpu::vec4(static_cast<float>(transferFunction_.components.size()),
    transferFunction_.colorScale, 0.0f, 0.0f);
}

const Buffer& Scene::buffer(std::uint32_t binding, bool adaptive, bool exact) const
{
  switch (binding)
  {
    case SQ_BINDING_STEP_TABLE: return stepTable_;
    case SQ_BINDING_MACROCELLS: return adaptive ? macrocells_ : placeholder_;
    case SQ_BINDING_PREINTEGRATION: return exact ? preIntegration_ : placeholder_;
    case SQ_BINDING_TRANSFER_KNOTS: return exact ? transferKnots_ : placeholder_;
    case SQ_BINDING_TRANSFER_INTERVALS: return exact ? transferIntervals_ : placeholder_;
    default: return placeholder_;
  }
}

} // namespace sq::vulkan
