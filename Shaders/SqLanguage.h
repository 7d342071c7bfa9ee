// The bridge that lets one header of math compile both as C++ and as GLSL. Included by the
// shared math headers (SqCellShapes.h, SqRayBox.h, SqInterpolation.h, SqCompositing.h,
// SqPreIntegration.h); see Documentation/ARCHITECTURE.md, "Where the CPU and the GPU mirror
// each other".
//   SQ_REAL_FUNCTION   before a function over the real type: `template <class Real> inline` in
//                      C++ (double on the CPU, through GLM), nothing in GLSL (float)
//   Real, SqVec3, SqMat3  the real type, its 3-vector and 3x3 matrix
//   SQ_FUNCTION        before a float-only function: `inline` in C++, nothing in GLSL; such a
//                      function is written in GLSL's words (vec3, vec4, mix, clamp, 1.0f), which
//                      sq::shared maps onto GLM and std in C++
//   SQ_OUT(T), SQ_INOUT(T)  an out or in-out parameter: T& in C++, out T / inout T in GLSL
//   SQ_OUT_ARRAY(T, name, n)  an out array parameter
//   SQ_IN_ARRAY(T, name, n)   an array argument: a pointer in C++, an array of n in GLSL
//   SQ_BUFFER(T, name) a table the function reads: a first parameter `const T* name` in C++; in
//                      GLSL nothing, the function reads the storage buffer of that name
//                      (Bindings.glsl). SQ_PASS(name) is the matching argument.
//   SQ_REAL_MAX        the largest finite Real
// In C++ the functions live in namespace sq::shared.
#ifndef SQ_LANGUAGE_H
#define SQ_LANGUAGE_H

#ifdef __cplusplus
#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/common.hpp>
#include <glm/exponential.hpp>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#define SQ_REAL_FUNCTION template <class Real> inline
#define SQ_FUNCTION inline
#define SqVec3 glm::vec<3, Real>
#define SqMat3 glm::mat<3, 3, Real>
#define SQ_OUT(T) T&
#define SQ_INOUT(T) T&
#define SQ_OUT_ARRAY(T, name, n) T (&name)[n]
#define SQ_IN_ARRAY(T, name, n) const T* name
#define SQ_BUFFER(T, name) const T* name,
#define SQ_PASS(name) name,
#define SQ_REAL_MAX (std::numeric_limits<Real>::max())
#define SQ_SHARED_BEGIN                                                                            \
  namespace sq::shared                                                                             \
  {                                                                                                \
  using std::abs;                                                                                  \
  using std::ceil;                                                                                 \
  using std::exp;                                                                                  \
  using std::floor;                                                                                \
  using std::max;                                                                                  \
  using std::min;                                                                                  \
  using std::pow;                                                                                  \
  using std::sqrt;                                                                                 \
  using glm::clamp;                                                                                \
  using glm::determinant;                                                                          \
  using glm::dot;                                                                                  \
  using glm::inverse;                                                                              \
  using glm::length;                                                                               \
  using glm::mix;                                                                                  \
  using glm::transpose;                                                                            \
  using vec3 = glm::vec3;                                                                          \
  using vec4 = glm::vec4;
#define SQ_SHARED_END }
#else
#define SQ_REAL_FUNCTION
#define SQ_FUNCTION
#define Real float
#define SqVec3 vec3
#define SqMat3 mat3
#define SQ_OUT(T) out T
#define SQ_INOUT(T) inout T
#define SQ_OUT_ARRAY(T, name, n) out T name[n]
#define SQ_IN_ARRAY(T, name, n) T name[n]
#define SQ_BUFFER(T, name)
#define SQ_PASS(name)
#define SQ_REAL_MAX 3.0e38
#define SQ_SHARED_BEGIN
#define SQ_SHARED_END
#endif

#endif // SQ_LANGUAGE_H
