#include "RenderTypes.h"

#include "SqCompositing.h"
#include "SqPixel.h"
#include "SqShared.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <glm/common.hpp>

namespace sq
{

const char* traversalMethodName(TraversalMethod method)
{
  return method == TraversalMethod::Segment ? "segment"
    : method == TraversalMethod::Point      ? "point"
                                            : "hybrid";
}

bool parseTraversalMethod(const std::string& text, TraversalMethod& method)
{
  if (text == "segment")
  {
    method = TraversalMethod::Segment;
    return true;
  }
  if (text == "point")
  {
    method = TraversalMethod::Point;
    return true;
  }
  if (text == "hybrid")
  {
    method = TraversalMethod::Hybrid;
    return true;
  }
  return false;
}

const char* samplingName(Sampling sampling)
{
  return sampling == Sampling::Fixed ? "fixed" : "adaptive";
}

const char* integrationName(Integration integration)
{
  return integration == Integration::Sampled ? "sampled" : "exact";
}

bool parseSampling(const std::string& text, Sampling& sampling)
{
  if (text != "fixed" && text != "adaptive")
  {
    return false;
  }
  sampling = text == "fixed" ? Sampling::Fixed : Sampling::Adaptive;
  return true;
}

bool parseIntegration(const std::string& text, Integration& integration)
{
  if (text != "sampled" && text != "exact")
  {
    return false;
  }
  integration = text == "sampled" ? Integration::Sampled : Integration::Exact;
  return true;
}

const std::vector<Light>& Shading::shiningLights() const
{
  static const std::vector<Light> headlight(1); // a default Light is a white headlight
  return lights.empty() ? headlight : lights;
}

glm::vec3 Shading::apply(const glm::vec3& color, const glm::dvec3& gradient, const glm::vec3& viewDirection) const
{
  // The unit gradient in double (a tiny or huge gradient normalizes), the light in
  // Shaders/SqCompositing.h, shared with the shaders.
  const double length = glm::length(gradient);
  const glm::vec4 k(ambient, diffuse, specular, specularPower);
  glm::vec3 lit = shared::ambientLight(color, k);
  if (!(length > 0.0) || !std::isfinite(length))
  {
    return glm::clamp(lit, 0.0f, 1.0f);
  }
  const glm::vec3 normal(gradient / length);
  const glm::vec3 toViewer = -viewDirection;
  for (const Light& light : shiningLights())
  {
    lit += shared::lightTerm(color, normal, toViewer, light.headlight ? toViewer : light.direction,
      light.diffuse, light.specular, k);
  }
  return glm::clamp(lit, 0.0f, 1.0f);
}

std::string RenderRequest::validate() const
{
  std::ostringstream why;
  if (camera.width <= 0 || camera.height <= 0)
  {
    why << "the image size " << camera.width << "x" << camera.height << " is empty";
  }
  else if (!(step > 0.0) || !std::isfinite(step))
  {
    why << "the sampling step is " << step << ", it must be a positive finite distance";
  }
  else if (integration == Integration::Exact && method == TraversalMethod::Point)
  {
    why << "exact integration needs segment query or the hybrid method (a point query does not "
           "tell where a cell ends)";
  }
  else if (integration == Integration::Exact && sampling == Sampling::Adaptive)
  {
    why << "exact integration takes every cell's whole segment; adaptive sampling does not "
           "apply to it";
  }
  else if (shading.enabled && integration == Integration::Exact)
  {
    why << "shading needs sampled integration (exact integration composites whole segments, "
           "not shaded samples)";
  }
  else if (clipPlanes.size() > SQ_MAX_CLIP_PLANES)
  {
    why << clipPlanes.size() << " clipping planes; at most " << SQ_MAX_CLIP_PLANES << " are supported";
  }
  else if (shading.enabled && shading.lights.size() > SQ_MAX_LIGHTS)
  {
    why << shading.lights.size() << " lights; at most " << SQ_MAX_LIGHTS << " are supported";
  }
  else if (shading.enabled && std::any_of(shading.lights.begin(), shading.lights.end(), [](const Light& l) {
             const float sum = l.direction.x + l.direction.y + l.direction.z + l.diffuse.r + l.diffuse.g +
               l.diffuse.b + l.specular.r + l.specular.g + l.specular.b;
             return !std::isfinite(sum) || (!l.headlight && !(glm::length(l.direction) > 0.5f));
           }))
  {
    why << "a light has a non-finite colour or direction, or no direction";
  }
  else if (std::any_of(clipPlanes.begin(), clipPlanes.end(), [](const glm::dvec4& p) {
             return !std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) ||
               !std::isfinite(p.w) || (p.x == 0.0 && p.y == 0.0 && p.z == 0.0);
           }))
  {
    why << "a clipping plane has a zero or non-finite normal or offset";
  }
  else if (shading.enabled &&
    !(shading.ambient >= 0.0f && shading.diffuse >= 0.0f && shading.specular >= 0.0f &&
      shading.specularPower >= 0.0f && std::isfinite(shading.specularPower)))
  {
    why << "the shading coefficients must be finite and not negative";
  }
  else if (!depthNdc.empty() &&
    depthNdc.size() != static_cast<std::size_t>(camera.width) * camera.height)
  {
    why << "the depth buffer has " << depthNdc.size() << " values for a " << camera.width << "x"
        << camera.height << " image";
  }
  return why.str();
}

std::string RenderStats::toJson(const std::string& mapperName) const
{
  std::ostringstream json;
  json.precision(9);
  json << "{\n"
       << "  \"backend\": \"" << backend << "\",\n"
       << "  \"device\": \"" << (device.empty() ? "cpu" : device) << "\",\n"
       << "  \"method\": \"" << method << "\",\n"
       << "  \"sampling\": \"" << sampling << "\",\n"
       << "  \"integration\": \"" << integration << "\",\n"
       << "  \"shaded\": " << (shaded ? "true" : "false") << ",\n"
       << "  \"jittered\": " << (jittered ? "true" : "false") << ",\n"
       << "  \"mapper\": \"" << mapperName << "\",\n"
       << "  \"width\": " << width << ",\n"
       << "  \"height\": " << height << ",\n"
       << "  \"threads\": " << threads << ",\n"
       << "  \"build_seconds\": " << buildSeconds << ",\n"
       << "  \"render_seconds\": " << renderSeconds << ",\n"
       << "  \"device_traversal_seconds\": " << deviceTraversalSeconds << ",\n"
       << "  \"device_finish_seconds\": " << deviceFinishSeconds << ",\n"
       << "  \"device_copy_seconds\": " << deviceCopySeconds << ",\n"
       << "  \"rays\": " << rays << ",\n"
       << "  \"queries_total\": " << queriesTotal << ",\n"
       << "  \"queries_per_ray_mean\": " << queriesPerRayMean << ",\n"
       << "  \"queries_per_ray_max\": " << queriesPerRayMax << ",\n"
       << "  \"samples_total\": " << samplesTotal << ",\n"
       << "  \"cells_crossed\": " << cellsCrossed << ",\n"
       << "  \"walked_cells\": " << walkedCells << ",\n"
       << "  \"lost_rays\": " << lostRays << ",\n"
       << "  \"tie_rule_queries\": " << tieRuleQueries << ",\n"
       << "  \"nan_pixels\": " << nanPixels << ",\n"
       << "  \"acceleration_structure_bytes\": " << accelerationStructureBytes << ",\n"
       << "  \"bytes_per_cell\": "
       << (renderedCells ? static_cast<double>(accelerationStructureBytes) / renderedCells : 0.0)
       << ",\n"
       << "  \"face_set_bytes\": " << faceSetBytes << ",\n"
       << "  \"cells_set_up_bytes\": " << cellsSetUpBytes << ",\n"
       << "  \"device_bytes\": " << deviceBytes << ",\n"
       << "  \"device_mesh_bytes\": " << deviceMeshBytes << ",\n"
       << "  \"device_bytes_per_cell\": "
       << (renderedCells ? static_cast<double>(deviceBytes) / renderedCells : 0.0) << ",\n"
       << "  \"device_layout\": \"" << deviceLayout << "\",\n"
       << "  \"device_split_rounds\": " << deviceSplitRounds << ",\n"
       << "  \"rendered_cells\": " << renderedCells << ",\n"
       << "  \"degenerate_cells_dropped\": " << degenerateCellsDropped << ",\n"
       << "  \"inverted_cells_reoriented\": " << invertedCellsReoriented << ",\n"
       << "  \"boundary_faces\": " << boundaryFaces << ",\n"
       << "  \"hull_faces\": " << hullFaces << "\n"
       << "}\n";
  return json.str();
}

void quantizePixel(const glm::vec4& rgba, std::uint8_t* out)
{
  for (int k = 0; k < 4; ++k)
  {
    out[k] = static_cast<std::uint8_t>(shared::unorm8(rgba[k]));
  }
}

std::vector<std::uint8_t> quantizeImage(const std::vector<glm::vec4>& rgba)
{
  std::vector<std::uint8_t> bytes(4 * rgba.size());
  for (std::size_t i = 0; i < rgba.size(); ++i)
  {
    quantizePixel(rgba[i], &bytes[4 * i]);
  }
  return bytes;
}

std::vector<std::uint8_t> colorQueryCounts(
  const std::vector<std::uint32_t>& counts, std::uint32_t maxCount)
{
  if (maxCount == 0 && !counts.empty())
  {
    maxCount = *std::max_element(counts.begin(), counts.end());
  }
  std::vector<std::uint8_t> rgb(counts.size() * 3);
  for (std::size_t i = 0; i < counts.size(); ++i)
  {
    const double x = maxCount ? std::min(1.0, static_cast<double>(counts[i]) / maxCount) : 0.0;
    // Piecewise-linear blue -> cyan -> green -> yellow -> red.
    const double r = std::clamp(4.0 * x - 2.0, 0.0, 1.0);
    const double g = x < 0.75 ? std::clamp(4.0 * x, 0.0, 1.0) : std::clamp(4.0 - 4.0 * x, 0.0, 1.0);
    const double b = std::clamp(2.0 - 4.0 * x, 0.0, 1.0);
    rgb[3 * i + 0] = static_cast<std::uint8_t>(std::lround(255.0 * r));
    rgb[3 * i + 1] = static_cast<std::uint8_t>(std::lround(255.0 * g));
    rgb[3 * i + 2] = static_cast<std::uint8_t>(std::lround(255.0 * b));
  }
  return rgb;
}

} // namespace sq
