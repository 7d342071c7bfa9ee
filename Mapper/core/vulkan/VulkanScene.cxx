#include "VulkanScene.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <vector>

#include "PreIntegration.h"

namespace sq::vulkan
{

Scene::Scene(const Context& context)
  : context_(context)
  , placeholder_(context.createBuffer(16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true))
{
}

void Scene::releaseGeometry()
{
  context_.waitIdle();
  tlas_.reset();
  blas_.reset();
  for (Buffer* b : { &points_, &indices_, &triangles_, &faces_, &cells_, &connectivity_, &cellFaces_,
         &blasBuffer_, &tlasBuffer_, &instances_ })
  {
    *b = Buffer{};
  }
  geometry_.reset();
  structureBytes_ = 0;
}

DeviceObject<VkAccelerationStructureKHR> Scene::buildStructure(VkAccelerationStructureTypeKHR type,
  const VkAccelerationStructureGeometryKHR& geometryInfo, std::uint32_t primitiveCount, Buffer& storage)
{
  VkAccelerationStructureBuildGeometryInfoKHR build{
    VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_BUILD_GEOMETRY_INFO_KHR
  };
  build.type = type;
  build.flags = VK_BUILD_ACCELERATION_STRUCTURE_PREFER_FAST_TRACE_BIT_KHR;
  build.mode = VK_BUILD_ACCELERATION_STRUCTURE_MODE_BUILD_KHR;
  build.geometryCount = 1;
  build.pGeometries = &geometryInfo;
  VkAccelerationStructureBuildSizesInfoKHR sizes{ VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_BUILD_SIZES_INFO_KHR };
  const VkDevice device = context_.device();
  context_.getBuildSizes(device, VK_ACCELERATION_STRUCTURE_BUILD_TYPE_DEVICE_KHR, &build, &primitiveCount, &sizes);
  storage = context_.createBuffer(sizes.accelerationStructureSize,
    VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_STORAGE_BIT_KHR, false);
  VkAccelerationStructureCreateInfoKHR createInfo{ VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_CREATE_INFO_KHR };
  createInfo.buffer = storage.get();
  createInfo.size = sizes.accelerationStructureSize;
  createInfo.type = type;
  VkAccelerationStructureKHR handle = VK_NULL_HANDLE;
  check(context_.createAS(device, &createInfo, nullptr, &handle), "vkCreateAccelerationStructureKHR");
  DeviceObject<VkAccelerationStructureKHR> structure(device, handle, context_.destroyAS);
  const VkDeviceSize alignment =
    std::max<VkDeviceSize>(1, context_.structureProperties().minAccelerationStructureScratchOffsetAlignment);
  const Buffer scratch = context_.createBuffer(sizes.buildScratchSize + alignment, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, false);
  build.dstAccelerationStructure = handle;
  build.scratchData.deviceAddress = (scratch.address + alignment - 1) / alignment * alignment;
  VkAccelerationStructureBuildRangeInfoKHR range{ primitiveCount, 0, 0, 0 };
  const VkAccelerationStructureBuildRangeInfoKHR* ranges = &range;
  context_.submitAndWait([&](VkCommandBuffer commands) { context_.cmdBuildAS(commands, 1, &build, &ranges); });
  structureBytes_ += sizes.accelerationStructureSize;
  return structure;
}

void Scene::setGeometry(std::shared_ptr<const MeshGeometry> g, const BuildProgress& progress)
{
  releaseGeometry();
  progress.report(0.0);
  const auto start = std::chrono::steady_clock::now();
  const FaceSet& fs = g->faces;
  const Mesh& mesh = g->mesh;
  const VkBufferUsageFlags storage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  const VkBufferUsageFlags buildInput = VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_BUILD_INPUT_READ_ONLY_BIT_KHR;

  std::vector<glm::vec4> pointData(mesh.pointCount());
  for (std::size_t i = 0; i < mesh.pointCount(); ++i)
  {
    pointData[i] = glm::vec4(glm::vec3(mesh.points[i]), 1.0f);
  }
  std::vector<gpu::TriangleRecord> triangleData(fs.triangles.size());
  for (std::size_t t = 0; t < fs.triangles.size(); ++t)
  {
    // The unit normal in float: the shaders' planes (the CPU computes them in double from the points).
    const std::uint32_t face = fs.faceOfTriangle(static_cast<std::uint32_t>(t));
    triangleData[t].normal = glm::vec4(glm::vec3(glm::normalize(g->triangleNormal(static_cast<std::uint32_t>(t)))),
      fs.folded(face) ? 1.0f : 0.0f);
    triangleData[t].face = glm::ivec4(static_cast<int>(face), static_cast<int>(fs.triangles[t].x),
      static_cast<int>(fs.triangles[t].y), static_cast<int>(fs.triangles[t].z));
  }
  std::vector<gpu::FaceRecord> faceData(fs.faces.size());
  for (std::size_t f = 0; f < fs.faces.size(); ++f)
  {
    const Face& face = fs.faces[f];
    const IndexRange triangles = fs.triangleRange(static_cast<std::uint32_t>(f));
    faceData[f].cells = glm::ivec4(face.innerCell, face.outerCell, static_cast<int>(triangles.begin),
      static_cast<int>(triangles.end - triangles.begin));
  }
  std::vector<glm::uvec4> cellData(mesh.cellCount());
  shapeMask_ = 0;
  for (std::size_t c = 0; c < mesh.cellCount(); ++c)
  {
    const auto shape = static_cast<std::uint32_t>(mesh.cellShapes[c]);
    const IndexRange entries = fs.cellFaceRange(c);
    cellData[c] = glm::uvec4(static_cast<std::uint32_t>(mesh.cellOffsets[c]),
      shape | (fs.convex(c) ? 0x100u : 0u) | (fs.cellForm[c] == FaceSet::CellStarShaped ? 0x200u : 0u),
      entries.begin, entries.end - entries.begin);
    if (entries.end > entries.begin)
    {
      shapeMask_ |= 1u << shape;
    }
  }

  progress.report(0.2);
  try
  {
    points_ = context_.upload(pointData.data(), pointData.size() * sizeof(glm::vec4), storage | buildInput);
    indices_ = context_.upload(fs.triangles.data(), fs.triangles.size() * sizeof(glm::u32vec3), buildInput);
    triangles_ = context_.upload(triangleData.data(), triangleData.size() * sizeof(gpu::TriangleRecord), storage);
    faces_ = context_.upload(faceData.data(), faceData.size() * sizeof(gpu::FaceRecord), storage);
    cells_ = context_.upload(cellData.data(), cellData.size() * sizeof(glm::uvec4), storage);
    connectivity_ = context_.upload(mesh.connectivity.data(), mesh.connectivity.size() * sizeof(std::int32_t), storage);
    // The face set's own encoding: the face id, or -id - 1 where its normal points into the cell.
    cellFaces_ = context_.upload(fs.cellFaces.data(), fs.cellFaces.size() * sizeof(std::int32_t), storage);
    progress.report(0.4);
    buildStructures(static_cast<std::uint32_t>(mesh.pointCount()), static_cast<std::uint32_t>(fs.triangles.size()));
    progress.report(1.0); // a stop here still keeps nothing
  }
  catch (...)
  {
    releaseGeometry();
    throw;
  }
  structureBytes_ += points_.size + indices_.size + triangles_.size + faces_.size + cells_.size +
    connectivity_.size + cellFaces_.size;
  geometry_ = std::move(g);
  ++asBuilds_;
  const auto stop = std::chrono::steady_clock::now();
  buildSeconds_ = geometry_->faceSetSeconds + std::chrono::duration<double>(stop - start).count();
  macrocellCache_.geometryOrScalarsChanged();
  macrocellsDirty_ = true;
}

// The BLAS over the face triangles (already uploaded) and a TLAS with one instance of it.
void Scene::buildStructures(std::uint32_t pointCount, std::uint32_t triangleCount)
{
  const VkBufferUsageFlags buildInput = VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_BUILD_INPUT_READ_ONLY_BIT_KHR;
  // BLAS over the face triangles. Not opaque: the traversal shaders see every candidate
  // and apply the exit-face tie rule.
  VkAccelerationStructureGeometryKHR triangleGeometry{ VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_KHR };
  triangleGeometry.geometryType = VK_GEOMETRY_TYPE_TRIANGLES_KHR;
  auto& tri = triangleGeometry.geometry.triangles;
  tri = { VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_TRIANGLES_DATA_KHR };
  tri.vertexFormat = VK_FORMAT_R32G32B32_SFLOAT;
  tri.vertexData.deviceAddress = points_.address;
  tri.vertexStride = sizeof(glm::vec4);
  tri.maxVertex = pointCount - 1;
  tri.indexType = VK_INDEX_TYPE_UINT32;
  tri.indexData.deviceAddress = indices_.address;
  blas_ = buildStructure(VK_ACCELERATION_STRUCTURE_TYPE_BOTTOM_LEVEL_KHR, triangleGeometry, triangleCount, blasBuffer_);

  // TLAS: one instance, identity transform (the mesh is already in its local frame).
  VkAccelerationStructureDeviceAddressInfoKHR addressInfo{
    VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_DEVICE_ADDRESS_INFO_KHR
  };
  addressInfo.accelerationStructure = blas_.get();
  VkAccelerationStructureInstanceKHR instance{};
  instance.transform.matrix[0][0] = instance.transform.matrix[1][1] = instance.transform.matrix[2][2] = 1.0f;
  instance.mask = 0xFF;
  instance.flags = VK_GEOMETRY_INSTANCE_TRIANGLE_FACING_CULL_DISABLE_BIT_KHR;
  instance.accelerationStructureReference = context_.getASAddress(context_.device(), &addressInfo);
  instances_ = context_.createBuffer(sizeof(instance), buildInput, true);
  std::memcpy(instances_.mapped, &instance, sizeof(instance));
  VkAccelerationStructureGeometryKHR instanceGeometry{ VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_KHR };
  instanceGeometry.geometryType = VK_GEOMETRY_TYPE_INSTANCES_KHR;
  instanceGeometry.geometry.instances = { VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_INSTANCES_DATA_KHR };
  instanceGeometry.geometry.instances.data.deviceAddress = instances_.address;
  tlas_ = buildStructure(VK_ACCELERATION_STRUCTURE_TYPE_TOP_LEVEL_KHR, instanceGeometry, 1, tlasBuffer_);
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
  if (scalarsDirty_)
  {
    context_.waitIdle();
    scalars_ = Buffer{}; // freed before its successor is allocated
    scalars_ = context_.upload(field_->values.data(), field_->values.size() * sizeof(float), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    scalarsDirty_ = false;
    ++uploads_;
  }
  const bool adaptive = request.sampling == Sampling::Adaptive;
  const bool exact = request.integration == Integration::Exact;
  const StepTable::Stores stores = adaptive ? StepTable::Stores::OpticalDepth : StepTable::Stores::Opacity;
  if (tableDirty_ || tableStep_ != request.step || tableStores_ != stores)
  {
    const StepTable table(transferFunction_, request.step, stores);
    tableStores_ = stores;
    context_.waitIdle();
    stepTable_ = Buffer{}; // freed before its successor is allocated
    stepTable_ = context_.upload(table.entries().data(), table.entries().size() * sizeof(glm::vec4),
      VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    tableRangeMin_ = static_cast<float>(table.rangeMin());
    tableScale_ = static_cast<float>(table.scale());
    tableLast_ = static_cast<float>(table.entries().size() - 1);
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
    macrocells_ = context_.upload(strides.data(), strides.size() * sizeof(std::uint32_t), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    macrocellLower_ = gpu::vec4(glm::vec3(grid.lower), 0.0f);
    macrocellSize_ = gpu::vec4(glm::vec3(grid.size), 0.0f);
    macrocellDims_ = gpu::vec4(glm::vec3(grid.dims), 0.0f);
    macrocellsDirty_ = false;
  }
  if (exact && !preIntegration_)
  {
    const std::vector<float>& values = PreIntegrationTable::instance().values();
    preIntegration_ = context_.upload(values.data(), values.size() * sizeof(float), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  }
  if (exact && knotsDirty_)
  {
    const PiecewiseLinearTransfer transfer(transferFunction_);
    const std::vector<gpu::TransferKnot>& knots = transfer.knots();
    context_.waitIdle();
    transferKnots_ = Buffer{}; // freed before their successors are allocated
    transferIntervals_ = Buffer{};
    transferKnots_ = context_.upload(knots.data(), knots.size() * sizeof(gpu::TransferKnot), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    transferIntervals_ = context_.upload(transfer.intervalOfEntry().data(),
      transfer.intervalOfEntry().size() * sizeof(int), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    transferParams_ = gpu::vec4(static_cast<float>(transfer.rangeMin()), static_cast<float>(transfer.scale()),
      transfer.last(), static_cast<float>(transfer.scalarTolerance()));
    knotsDirty_ = false;
  }
}

void Scene::fillFrameParams(gpu::FrameParams& params) const
{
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
}

const Buffer& Scene::buffer(std::uint32_t binding, bool adaptive, bool exact) const
{
  switch (binding)
  {
    case SQ_BINDING_POINTS: return points_;
    case SQ_BINDING_TRIANGLES: return triangles_;
    case SQ_BINDING_FACES: return faces_;
    case SQ_BINDING_CELLS: return cells_;
    case SQ_BINDING_CONNECTIVITY: return connectivity_;
    case SQ_BINDING_CELL_FACES: return cellFaces_;
    case SQ_BINDING_SCALARS: return scalars_;
    case SQ_BINDING_STEP_TABLE: return stepTable_;
    case SQ_BINDING_MACROCELLS: return adaptive ? macrocells_ : placeholder_;
    case SQ_BINDING_PREINTEGRATION: return exact ? preIntegration_ : placeholder_;
    case SQ_BINDING_TRANSFER_KNOTS: return exact ? transferKnots_ : placeholder_;
    case SQ_BINDING_TRANSFER_INTERVALS: return exact ? transferIntervals_ : placeholder_;
    default: return placeholder_;
  }
}

} // namespace sq::vulkan
