#include "Camera.h"

#include <cmath>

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

glm::dvec3 Camera::unproject(double ndcX, double ndcY, double ndcZ) const
{
  const glm::dvec4 p = ndcToLocal * glm::dvec4(ndcX, ndcY, ndcZ, 1.0);
  return glm::dvec3(p) / p.w;
}

Ray Camera::pixelRay(int x, int y) const
{
  const double ndcX = 2.0 * (x + 0.5) / width - 1.0;
  const double ndcY = 2.0 * (y + 0.5) / height - 1.0;
  const glm::dvec3 nearPoint = unproject(ndcX, ndcY, -1.0);
  const glm::dvec3 farPoint = unproject(ndcX, ndcY, 1.0);
  Ray ray;
  ray.origin = nearPoint;
  const glm::dvec3 span = farPoint - nearPoint;
  ray.farDistance = glm::length(span);
  ray.direction = ray.farDistance > 0.0 ? span / ray.farDistance : glm::dvec3(0.0, 0.0, -1.0);
  return ray;
}

double Camera::distanceAtDepth(const Ray& ray, int x, int y, double ndcZ) const
{
  const double ndcX = 2.0 * (x + 0.5) / width - 1.0;
  const double ndcY = 2.0 * (y + 0.5) / height - 1.0;
  return glm::dot(unproject(ndcX, ndcY, ndcZ) - ray.origin, ray.direction);
}

} // namespace sq
