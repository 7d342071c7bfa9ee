#include "PaperTable.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <ostream>
#include <sstream>

#include <glm/geometric.hpp>

namespace sqapp
{

sq::RenderRequest paperTableRequest(const sq::MeshGeometry& geometry, int width, int height)
{
  const glm::dvec3 lower = geometry.boundsLower, upper = geometry.boundsUpper;
  const glm::dvec3 centre = 0.5 * (lower + upper);
  const double diagonal = glm::length(upper - lower);
  const glm::dvec3 eye = centre + 1.3 * diagonal * glm::normalize(glm::dvec3(0.9, -1.3, 0.8));
  sq::RenderRequest request;
  request.camera = sq::Camera::lookAt(
    eye, centre, glm::dvec3(0, 0, 1), 30.0, 0.0, 0.05 * diagonal, 5.0 * diagonal, width, height);
  return request;
}

sq::TransferFunction paperTableTransferFunction(const sq::MeshGeometry& geometry, const sq::ScalarField& field)
{
  sq::TransferFunction tf = sq::TransferFunction::ramp(field.rangeMin, field.rangeMax,
    glm::vec3(0.23f, 0.30f, 0.75f), glm::vec3(0.71f, 0.02f, 0.15f), 0.0f, 1.0f);
  tf.unitDistance = glm::length(geometry.boundsUpper - geometry.boundsLower) / 8.0;
  return tf;
}

void warmUp(sq::Backend& backend, const sq::RenderRequest& request, double seconds)
{
  const auto start = std::chrono::steady_clock::now();
  do
    backend.render(request);
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < seconds);
}

namespace
{

double medianSeconds(sq::Backend& backend, const sq::RenderRequest& request, const PaperTableOptions& options,
  sq::RenderStats& stats)
{
  warmUp(backend, request, options.warmUpSeconds);
  std::vector<double> seconds;
  for (int f = 0; f < options.frames; ++f)
  {
    const sq::RenderResult result = backend.render(request);
    seconds.push_back(result.stats.renderSeconds);
    stats = result.stats;
  }
  std::sort(seconds.begin(), seconds.end());
  return seconds[seconds.size() / 2];
}

// Premultiplied RGBA (bottom row first) over black to 8-bit RGB, top row first.
std::vector<std::uint8_t> toRgb(const sq::RenderResult& result)
{
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(result.width) * result.height * 3);
  for (int y = 0; y < result.height; ++y)
    for (int x = 0; x < result.width; ++x)
    {
      const glm::vec4& c = result.rgba[static_cast<std::size_t>(y) * result.width + x];
      const std::size_t out = (static_cast<std::size_t>(result.height - 1 - y) * result.width + x) * 3;
      for (int k = 0; k < 3; ++k)
        rgb[out + k] = static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(c[k], 0.0f, 1.0f)));
    }
  return rgb;
}

std::vector<std::uint8_t> flipRows(const std::vector<std::uint8_t>& rgb, int width, int height)
{
  std::vector<std::uint8_t> out(rgb.size());
  const std::size_t row = static_cast<std::size_t>(width) * 3;
  for (int y = 0; y < height; ++y)
    std::copy_n(rgb.begin() + static_cast<std::ptrdiff_t>(y * row), row,
      out.begin() + static_cast<std::ptrdiff_t>((height - 1 - y) * row));
  return out;
}

} // namespace

std::vector<PaperTableRow> runPaperTable(sq::Backend& backend, const std::string& device,
  const std::string& meshName, std::shared_ptr<const sq::MeshGeometry> geometry,
  std::shared_ptr<const sq::ScalarField> field, const PaperTableOptions& options, PaperFigure* figure,
  std::ostream& progress)
{
  backend.setGeometry(geometry);
  backend.setScalars(field);
  backend.setTransferFunction(paperTableTransferFunction(*geometry, *field));
  sq::RenderRequest request = paperTableRequest(*geometry, options.width, options.height);
  request.sampling = sq::Sampling::Adaptive;
  std::vector<PaperTableRow> rows;
  for (const double minStep : options.minSteps)
  {
    PaperTableRow row;
    row.mesh = meshName;
    row.backend = sq::backendKindName(backend.kind());
    row.device = device;
    row.centering = field->centering == sq::ScalarCentering::Point ? "vertex-centered" : "cell-centered";
    row.cells = geometry->mesh.cellCount();
    row.minStep = minStep;
    request.step = minStep * geometry->meanCellSize;
    for (const sq::TraversalMethod method :
      { sq::TraversalMethod::Point, sq::TraversalMethod::Segment, sq::TraversalMethod::Hybrid })
    {
      progress << "sq-bench: " << meshName << ": " << row.backend << ", " << sq::traversalMethodName(method)
               << " query, minimum step " << minStep << "\n";
      progress.flush();
      request.method = method;
      sq::RenderStats stats;
      const double seconds = medianSeconds(backend, request, options, stats);
      const double fps = seconds > 0.0 ? 1.0 / seconds : 0.0;
      const double rays = static_cast<double>(std::max<std::uint64_t>(1, stats.rays));
      if (method == sq::TraversalMethod::Point)
      {
        row.fpsPoint = fps;
        row.queriesPerRayPoint = stats.queriesPerRayMean;
      }
      else if (method == sq::TraversalMethod::Hybrid)
      {
        row.fpsHybrid = fps;
        row.queriesPerRayHybrid = stats.queriesPerRayMean;
      }
      else
      {
        row.fpsSegment = fps;
        row.queriesPerRaySegment = stats.queriesPerRayMean;
        row.samplesPerRay = stats.samplesTotal / rays;
        row.cellsPerRay = stats.cellsCrossed / rays;
      }
    }
    rows.push_back(row);
  }
  if (figure)
  {
    request.step = options.figureMinStep * geometry->meanCellSize;
    request.queryCounts = true;
    request.method = sq::TraversalMethod::Segment;
    const sq::RenderResult segment = backend.render(request);
    request.method = sq::TraversalMethod::Point;
    const sq::RenderResult point = backend.render(request);
    figure->width = segment.width;
    figure->height = segment.height;
    figure->render = toRgb(segment);
    figure->maxQueries = std::max(*std::max_element(point.queryCounts.begin(), point.queryCounts.end()),
      *std::max_element(segment.queryCounts.begin(), segment.queryCounts.end()));
    figure->segmentQueries =
      flipRows(sq::colorQueryCounts(segment.queryCounts, figure->maxQueries), segment.width, segment.height);
    figure->pointQueries =
      flipRows(sq::colorQueryCounts(point.queryCounts, figure->maxQueries), point.width, point.height);
  }
  return rows;
}

std::string paperTableMarkdown(const std::vector<PaperTableRow>& rows)
{
  std::ostringstream md;
  std::size_t i = 0;
  while (i < rows.size())
  {
    std::size_t end = i;
    while (end < rows.size() && rows[end].mesh == rows[i].mesh && rows[end].backend == rows[i].backend &&
      rows[end].centering == rows[i].centering)
      ++end;
    const PaperTableRow& first = rows[i];
    md << "**" << first.mesh << "** (" << first.cells << " cells, " << first.centering << "), "
       << first.backend << " on " << first.device << "\n\n"
       << "| minimum adaptive step (mean cells) | segment query fps | point query fps | speed-up | "
          "queries/ray segment | queries/ray point | samples/ray | cells/ray | queries per cell crossed, segment | "
          "hybrid fps | hybrid / point | queries/ray hybrid |\n"
       << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    double best = 0.0, bestStep = 0.0;
    for (std::size_t r = i; r < end; ++r)
    {
      const PaperTableRow& row = rows[r];
      char line[512];
      std::snprintf(line, sizeof line, "| %g | %.3f | %.3f | %.2fx | %.1f | %.1f | %.1f | %.1f | %.2f | ",
        row.minStep, row.fpsSegment, row.fpsPoint, row.speedUp(), row.queriesPerRaySegment,
        row.queriesPerRayPoint, row.samplesPerRay, row.cellsPerRay,
        row.cellsPerRay > 0.0 ? row.queriesPerRaySegment / row.cellsPerRay : 0.0);
      md << line;
      if (row.fpsHybrid > 0.0)
      {
        std::snprintf(line, sizeof line, "%.3f | %.2fx | %.1f |\n", row.fpsHybrid,
          row.fpsPoint > 0.0 ? row.fpsHybrid / row.fpsPoint : 0.0, row.queriesPerRayHybrid);
        md << line;
      }
      else
      {
        md << "- | - | - |\n";
      }
      if (row.speedUp() > best)
      {
        best = row.speedUp();
        bestStep = row.minStep;
      }
    }
    char line[256];
    std::snprintf(line, sizeof line, "| highest speed-up | | | **%.2fx** (minimum step %g) | | | | | | | | |\n\n", best, bestStep);
    md << line;
    i = end;
  }
  return md.str();
}

std::shared_ptr<const sq::ScalarField> averageToCells(const sq::Mesh& mesh, const sq::ScalarField& pointField)
{
  std::vector<float> values(mesh.cellCount());
  for (std::size_t c = 0; c < mesh.cellCount(); ++c)
  {
    const std::int64_t n = mesh.cellOffsets[c + 1] - mesh.cellOffsets[c];
    double sum = 0.0;
    for (std::int64_t k = 0; k < n; ++k)
      sum += pointField.values[mesh.cellVertices(c)[k]];
    values[c] = static_cast<float>(sum / static_cast<double>(std::max<std::int64_t>(1, n)));
  }
  auto field = std::make_shared<sq::ScalarField>();
  field->setValues(sq::ScalarCentering::Cell, std::move(values));
  return field;
}

bool writePpm(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgb)
{
  std::ofstream file(path, std::ios::binary);
  file << "P6\n" << width << " " << height << "\n255\n";
  file.write(reinterpret_cast<const char*>(rgb.data()), static_cast<std::streamsize>(rgb.size()));
  return static_cast<bool>(file);
}

} // namespace sqapp
