#include "Camera.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/common.hpp>
#include <glm/ext/matrix_clip_space.hpp>
#include <glm/ext/matrix_transform.hpp>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace sq
{

Camera Camera::fromLocalToNdc(const glm::dmat4& localToNdc, int width, int height)
{
  Camera camera;
  camera.ndcToLocal = glm::inverse(localToNdc);
  camera.width = width;
  camera.height = height;
  return camera;
}

Camera Camera::lookAt(const glm::dvec3& eye, const glm::dvec3& center, const glm::dvec3& up,
  double viewAngleDegrees, double parallelHeight, double nearPlane, double farPlane, int width,
  int height)
{
  const double aspect = height > 0 ? static_cast<double>(width) / height : 1.0;
  const glm::dmat4 view = glm::lookAt(eye, center, up);
  glm::dmat4 projection;
  if (viewAngleDegrees > 0.0)
  {
    projection = glm::perspective(glm::radians(viewAngleDegrees), aspect, nearPlane, farPlane);
  }
  else
  {
    const double h = 0.5 * parallelHeight;
    projection = glm::ortho(-h * aspect, h * aspect, -h, h, nearPlane, farPlane);
  }
  return fromLocalToNdc(projection * view, width, height);
}

PixelRect Camera::pixelsCovering(const glm::dvec3& lower, const glm::dvec3& upper) const
{
  const PixelRect whole{ 0, 0, width, height };
  const glm::dmat4 localToNdc = glm::inverse(ndcToLocal);
  glm::dvec2 least(std::numeric_limits<double>::infinity());
  glm::dvec2 greatest(-std::numeric_limits<double>::infinity());
  for (int corner = 0; corner < 8; ++corner)
  {
    const glm::dvec3 p((corner & 1) ? upper.x : lower.x, (corner & 2) ? upper.y : lower.y, (corner & 4) ? upper.z : lower.z);
    const glm::dvec4 clip = localToNdc * glm::dvec4(p, 1.0);
    if (!(clip.w > 0.0))
    {
      return whole; // behind the eye (or a matrix of the other sign): no bound from the corners
    }
    // The pixel whose centre the corner projects onto: centre x + 0.5 lies at NDC 2 (x + 0.5) / width - 1.
    const glm::dvec2 pixel((clip.x / clip.w + 1.0) * 0.5 * width - 0.5, (clip.y / clip.w + 1.0) * 0.5 * height - 0.5);
    least = glm::min(least, pixel);
    greatest = glm::max(greatest, pixel);
  }
  if (!std::isfinite(least.x) || !std::isfinite(least.y) || !std::isfinite(greatest.x) || !std::isfinite(greatest.y))
  {
    return whole;
  }
  // Clamped in double before the conversion: a corner far off the image has no int pixel.
  auto cut = [](double x, int size) { return static_cast<int>(std::clamp(x, 0.0, static_cast<double>(size))); };
  PixelRect rect;
  rect.x0 = cut(std::floor(least.x) - 1.0, width);
  rect.y0 = cut(std::floor(least.y) - 1.0, height);
  rect.x1 = cut(std::ceil(greatest.x) + 2.0, width);
  rect.y1 = cut(std::ceil(greatest.y) + 2.0, height);
  return rect;
}

glm::dvec3 Camera::unproject(double ndcX, double ndcY, double ndcZ) const
{
  const glm::dvec4 p = ndcToLocal * glm::dvec4(ndcX, ndcY, ndcZ, 1.0);
  return glm::dvec3(p) / p.w;
}

namespace
{

/// The normalized device coordinate of pixel i's centre in an image `size` pixels across.
double pixelCentreNdc(int i, int size)
{
  return 2.0 * (i + 0.5) / size - 1.0;
}

/// The ray from a pixel's near point to its far point.
Ray rayBetween(const glm::dvec3& nearPoint, const glm::dvec3& farPoint)
{
  Ray ray;
  ray.origin = nearPoint;
  const glm::dvec3 span = farPoint - nearPoint;
  ray.farDistance = glm::length(span);
  ray.direction = ray.farDistance > 0.0 ? span / ray.farDistance : glm::dvec3(0.0, 0.0, -1.0);
  return ray;
}

} // namespace

Ray Camera::pixelRay(int x, int y) const
{
  const double ndcX = pixelCentreNdc(x, width), ndcY = pixelCentreNdc(y, height);
  return rayBetween(unproject(ndcX, ndcY, -1.0), unproject(ndcX, ndcY, 1.0));
}

void Camera::rowRays(int x0, int y, int count, Ray* rays) const
{
  const double ndcY = pixelCentreNdc(y, height);
  const double ndcX0 = pixelCentreNdc(x0, width), ndcX1 = pixelCentreNdc(x0 + 1, width);
  const glm::dvec3 near0 = unproject(ndcX0, ndcY, -1.0), far0 = unproject(ndcX0, ndcY, 1.0);
  const glm::dvec3 nearStep = unproject(ndcX1, ndcY, -1.0) - near0, farStep = unproject(ndcX1, ndcY, 1.0) - far0;
  for (int i = 0; i < count; ++i)
  {
    rays[i] = rayBetween(near0 + double(i) * nearStep, far0 + double(i) * farStep);
  }
}

double Camera::distanceAtDepth(const Ray& ray, int x, int y, double ndcZ) const
{
  return glm::dot(unproject(pixelCentreNdc(x, width), pixelCentreNdc(y, height), ndcZ) - ray.origin, ray.direction);
}

} // namespace sq
