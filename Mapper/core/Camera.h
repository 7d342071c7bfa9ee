// Primary rays from a camera given by its combined model-view-projection matrix, in the
// OpenGL/VTK convention (normalized device coordinates in [-1, 1]^3). Perspective and parallel
// projections are handled alike: a pixel's ray runs from its point on the near plane to its
// point on the far plane.
#pragma once

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

namespace sq
{

struct Ray
{
  glm::dvec3 origin{ 0.0 }; ///< on the near plane, in the mesh's local frame
  glm::dvec3 direction{ 0.0, 0.0, -1.0 }; ///< unit length
  double farDistance = 0.0; ///< distance from origin to the far plane along direction
  /// Distance from origin before which nothing is taken: 0, or where jittering moved the origin
  /// back (RenderRequest::jitter), the near plane.
  double nearDistance = 0.0;
};

/// A rectangle of pixels, [x0, x1) x [y0, y1).
struct PixelRect
{
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

struct Camera
{
  /// Maps normalized device coordinates to the mesh's local frame: the inverse of
  /// projection * view * model, followed by the shift to the local origin.
  glm::dmat4 ndcToLocal{ 1.0 };
  int width = 0; ///< image size in pixels
  int height = 0;

  /// Builds the camera from a local-frame-to-NDC matrix (projection * view * model with the
  /// local origin folded in).
  static Camera fromLocalToNdc(const glm::dmat4& localToNdc, int width, int height);

  /// Convenience for tests and tools: a camera looking from `eye` to `center` (local frame).
  /// viewAngleDegrees > 0 gives a perspective projection; otherwise `parallelHeight` is the
  /// height of the view in world units (VTK's ParallelScale is half of it).
  static Camera lookAt(const glm::dvec3& eye, const glm::dvec3& center, const glm::dvec3& up,
    double viewAngleDegrees, double parallelHeight, double nearPlane, double farPlane, int width,
    int height);

  /// The ray through the centre of pixel (x, y); y = 0 is the bottom row, as in VTK images.
  Ray pixelRay(int x, int y) const;

  /// The rays of pixels x0 .. x0 + count - 1 of row y into rays[0 .. count - 1]: pixelRay's
  /// rays to rounding, their near and far points stepped along the row (affine in x: the
  /// unprojection's w does not depend on x or y for perspective and parallel projections), four
  /// unprojections a row instead of two a pixel.
  void rowRays(int x0, int y, int count, Ray* rays) const;

  /// Distance along `ray` to the point of pixel (x, y) at normalized depth ndcZ (-1 near,
  /// +1 far): how far a ray may go before opaque geometry at that depth hides the rest.
  double distanceAtDepth(const Ray& ray, int x, int y, double ndcZ) const;

  /// The pixels whose rays can meet the box [lower, upper]: the rectangle around the projection
  /// of its corners, a pixel wider on each side (rounding), cut to the image. A ray meets the box
  /// only where its pixel lies in the box's projection, the convex hull of its corners' where the
  /// whole box is in front of the eye; where it is not (a corner behind the eye or on its plane,
  /// the camera inside the box), the whole image.
  PixelRect pixelsCovering(const glm::dvec3& lower, const glm::dvec3& upper) const;

private:
  glm::dvec3 unproject(double ndcX, double ndcY, double ndcZ) const;
};

} // namespace sq
