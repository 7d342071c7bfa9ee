// A slow, double-precision reference for the backends' images (the hard-case tests, sq-bench),
// independent of what it checks:
// no face set, no ray-tracing structure, no traversal. Every sample is located by testing the
// cells near it (a uniform bin grid over the cells' bounding boxes) with the cell's own
// geometry: barycentric coordinates for tetrahedra, the inverse of the trilinear (or wedge,
// pyramid) map for the other shapes.
//
// The samples are the backends' samples: whole multiples of the step from each pixel ray's
// origin, front-to-back emission-absorption with the same per-step opacity definition
// (TransferFunction.h) and early termination. Two images of one scene differ therefore only
// where the backends put a sample in a different cell or compute a value in float.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec4.hpp>

#include "Mesh.h"
#include "RenderTypes.h"
#include "TransferFunction.h"

namespace sq
{

struct ReferenceImage
{
  int width = 0;
  int height = 0;
  std::vector<glm::dvec4> rgba; ///< premultiplied, row-major, y = 0 at the bottom
  /// Per pixel, the summed step opacity of the ray's ambiguous samples: samples within the face
  /// tolerance of a place where the image may jump (the mesh's boundary; for cell data, any
  /// face between cells of different value). A backend may count such a sample on either side;
  /// each one changes every channel by at most its opacity.
  std::vector<double> ambiguity;
  std::uint64_t samples = 0; ///< samples that fell inside a cell
  std::uint64_t ambiguousSamples = 0;
};

/// Renders `mesh` (local frame, as MeshGeometry holds it) for `request`'s camera, step and
/// early termination. Cells whose volume is zero to double precision are skipped, as the
/// backends drop them. Depth buffers and query counts are ignored.
/// Tolerance of a point query: 1e-6 of the cells' bounding-box diagonal, the backends'
/// MeshGeometry::faceTolerance().
ReferenceImage renderReference(const Mesh& mesh, const ScalarField& field,
  const TransferFunction& transferFunction, const RenderRequest& request);

/// The exact reference: every cell's segment along each pixel ray, found by clipping the ray
/// with the planes of the cell's faces (exact for cells with planar faces: every tetrahedron),
/// integrated in double in closed form through the transfer function's table as piecewise
/// linear: one piece per table interval crossed, transparency exp(-(tau0 + tau1) l / 2) and
/// emission c0 - c1 T + (c1 - c0) M (PreIntegration.h's formula, here with M by double
/// quadrature, no table, no float, no merged knots). The scalar is linear along a tetrahedron's
/// segment; other shapes' segments are cut into 32 pieces, the scalar at their ends from the
/// cell's own map in double. The cells near a ray come from a bin grid over the cells' bounding
/// boxes, as renderReference's; no face set, no ray-tracing structure, no traversal. The whole
/// integral (early termination ignored); `request.step` is not used. Rows in parallel.
ReferenceImage renderExactReference(const Mesh& mesh, const ScalarField& field,
  const TransferFunction& transferFunction, const RenderRequest& request);

/// Differences between a backend's image and another image over all RGBA channels.
struct RgbaDifference
{
  double maxAbs = 0.0;
  /// Against a reference: the largest difference beyond the pixel's ambiguity (what the
  /// tolerance bounds).
  double maxBeyondAmbiguity = 0.0;
  double rmse = 0.0;
  std::size_t pixelsOver = 0; ///< pixels with a channel differing by more than the threshold
  std::size_t nonFinite = 0; ///< pixels of the first image with a NaN or Inf channel
};

RgbaDifference compareRgba(const std::vector<glm::vec4>& image, const std::vector<glm::dvec4>& reference,
  double threshold);
/// Against a reference image: a pixel counts as over when it differs by more than `threshold`
/// plus the pixel's ambiguity.
RgbaDifference compareToReference(const std::vector<glm::vec4>& image, const ReferenceImage& reference,
  double threshold);
RgbaDifference compareRgba(const std::vector<glm::vec4>& image, const std::vector<glm::vec4>& other,
  double threshold);

/// The root mean square of `error` (an image's difference from a reference, `channels` values
/// per pixel, row-major) after a box filter of (2 radius + 1)^2 pixels, clipped at the borders:
/// the error a viewer sees as structure, bands and rings, rather than as grain. Error that is
/// uncorrelated from pixel to pixel drops by about the box's width; coherent error does not.
double lowPassRmse(const std::vector<double>& error, int width, int height, int channels, int radius);

/// `image` minus `reference`, every RGBA channel (lowPassRmse's input).
std::vector<double> rgbaError(const std::vector<glm::vec4>& image, const std::vector<glm::dvec4>& reference);

} // namespace sq
