// The CPU core: an Embree BVH over the face triangles, traced with rtcIntersect1, multithreaded
// over image tiles on TBB's thread pool.
#pragma once

#include <atomic>
#include <memory>
#include <vector>

#include <embree3/rtcore.h>
#include <tbb/task_arena.h>

#include "Backend.h"
#include "CellSampler.h"
#include "Macrocells.h"

namespace sq
{

class EmbreeBackend final : public Backend
{
public:
  EmbreeBackend();
  ~EmbreeBackend() override;
  EmbreeBackend(const EmbreeBackend&) = delete;
  EmbreeBackend& operator=(const EmbreeBackend&) = delete;

  BackendKind kind() const override { return BackendKind::Embree; }
  using Backend::setGeometry;
  void setGeometry(
    std::shared_ptr<const MeshGeometry> geometry, const BuildProgress& progress) override;
  void setScalars(std::shared_ptr<const ScalarField> field) override;
  void setTransferFunction(const TransferFunction& transferFunction) override;
  RenderResult render(const RenderRequest& request) override;
  void release() override;

  /// Point query for one point of the mesh's local frame: the cell holding it, or -1 when it
  /// is outside the mesh (or no geometry is set).
  std::int32_t findCell(const glm::dvec3& localPoint) const;

  /// The traversal's query: the closest face from a point of the local frame along `direction`,
  /// with the tie rule; false where there is none (or no geometry is set). For tests that drive
  /// the traversal's pieces themselves (Testing/Cxx/FloatPath.cxx).
  bool closestFace(const glm::dvec3& origin, const glm::vec3& direction, float& distance, std::uint32_t& triangle) const;

  /// Bytes Embree allocated for the BVH (from its memory monitor), last build.
  std::size_t bvhBytes() const { return bvhBytes_; }

private:
  template <ScalarCentering Centering, TraversalMethod Method, Sampling Mode, Integration Integrate, bool Shade,
    bool Multi>
  void renderTiles(const RenderRequest& request, RenderResult& result);
  /// tetrahedra_ and affineCells_ for the current geometry and scalars.
  void setUpCellsAhead();

  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  std::shared_ptr<const MeshGeometry> geometry_;
  std::shared_ptr<const ScalarField> field_;
  TransferFunction transferFunction_;
  bool hasTransferFunction_ = false;
  MacrocellCache macrocells_;
  /// One-component point data on a small mesh (CellsSetUpAheadMaxBytes): every tetrahedron's
  /// interpolant and every hexahedron's and wedge's affine map, indexed by cell, for the
  /// samplers (CellSampler::useCellsSetUpAhead), built at the first frame after the geometry or
  /// the scalars change; empty otherwise.
  std::vector<LinearTetrahedron> tetrahedra_;
  std::vector<AffineCell> affineCells_;
  bool cellsSetUpValid_ = false;
  double buildSeconds_ = 0.0;
  std::size_t bvhBytes_ = 0;
  /// Rays per query packet: 16 or 8 where Embree traces that many natively on this CPU, else 0
  /// (no packets).
  int packetWidth_ = 0;
  std::string lastError_; // the last message of Embree's error callback
  std::atomic<std::ptrdiff_t> bytesInUse_{ 0 }; // kept by Embree's memory monitor
  // The frame's threads: TBB's pool limited to the request's thread count, kept across frames.
  std::unique_ptr<tbb::task_arena> arena_;
};

} // namespace sq
