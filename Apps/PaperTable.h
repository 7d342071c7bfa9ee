// The paper's Tables 1 and 2 (Rajendiran, Sarton, Dischler, "Volume visualization with
// ray-guided segment query"): frames per second of segment query and point query with adaptive
// sampling at each minimum step, per mesh and backend, both methods in one process so that
// their ratio holds; and its Figure 3 (the render and both methods' query-count images).
// VTK-free: sq-bench paper-table (VTK meshes) and sq-core-bench --paper-table (exported core
// meshes, on hosts without VTK) share it, and with it the scene.
//
// The scene: the camera looks at the mesh's centre from the direction (0.9, -1.3, 0.8) at 1.3
// bounding-box diagonals, 30 degree view angle; the transfer function is a blue-to-red ramp
// over the field's range with opacity rising linearly from 0 to 1, unit distance = diagonal / 8.
// Minimum steps are in mean cell sizes (MeshGeometry::meanCellSize).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "Backend.h"

namespace sqapp
{

struct PaperTableOptions
{
  int width = 512;
  int height = 512;
  int frames = 3; ///< timed frames per setting (median), after warmUp
  double warmUpSeconds = 1.0; ///< warmUp's least duration per setting (0: one frame)
  std::vector<double> minSteps{ 0.005, 0.05, 0.1, 0.2, 0.4, 0.8, 1.0 };
  /// The minimum step of the Figure 3 images.
  double figureMinStep = 0.1;
};

struct PaperTableRow
{
  std::string mesh, backend, device, centering;
  std::size_t cells = 0;
  double minStep = 0.0;
  double fpsSegment = 0.0, fpsPoint = 0.0;
  double queriesPerRaySegment = 0.0, queriesPerRayPoint = 0.0;
  /// The hybrid method beside the paper's two (0 where the backend does not run it).
  double fpsHybrid = 0.0, queriesPerRayHybrid = 0.0;
  double samplesPerRay = 0.0;
  double cellsPerRay = 0.0;
  double speedUp() const { return fpsPoint > 0.0 ? fpsSegment / fpsPoint : 0.0; }
};

/// Figure 3: 8-bit RGB images, row-major, top row first.
struct PaperFigure
{
  int width = 0, height = 0;
  std::vector<std::uint8_t> render, segmentQueries, pointQueries;
  std::uint32_t maxQueries = 0; ///< the colour scale's top, shared by both count images
};

/// The paper-table camera and transfer function for `geometry` and `field`.
sq::RenderRequest paperTableRequest(const sq::MeshGeometry& geometry, int width, int height);
sq::TransferFunction paperTableTransferFunction(const sq::MeshGeometry& geometry, const sq::ScalarField& field);

/// The benchmarks' warm-up before timed frames: renders `request` until a frame has been rendered
/// and at least `seconds` have passed. One frame builds what a setting builds (pipelines,
/// buffers, macrocells), but a GPU's clocks take longer to rise after the host's work: on an
/// NVIDIA H200 a 3-frame median of 30-40 ms frames after one warm-up frame came out anywhere
/// from a third of the speed to full speed (Bench/VULKAN_GPU.md, fifth session of 2026-12-24).
void warmUp(sq::Backend& backend, const sq::RenderRequest& request, double seconds = 1.0);

/// Runs every minimum step by both methods on `backend` (geometry, scalars and transfer function
/// set by this call); progress on `progress`. Throws what the backend throws.
std::vector<PaperTableRow> runPaperTable(sq::Backend& backend, const std::string& device,
  const std::string& meshName, std::shared_ptr<const sq::MeshGeometry> geometry,
  std::shared_ptr<const sq::ScalarField> field, const PaperTableOptions& options, PaperFigure* figure,
  std::ostream& progress);

/// The table in the paper's layout (one block per mesh and backend, a row per minimum step,
/// then the highest speed-up), markdown.
std::string paperTableMarkdown(const std::vector<PaperTableRow>& rows);

/// The field averaged over each cell's vertices (what vtkPointDataToCellData does): Table 2's
/// cell-centred twin of Table 1's vertex-centred field.
std::shared_ptr<const sq::ScalarField> averageToCells(const sq::Mesh& mesh, const sq::ScalarField& pointField);

/// Writes `rgb` (width x height, top row first) as a binary PPM; false on failure.
bool writePpm(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgb);

} // namespace sqapp
