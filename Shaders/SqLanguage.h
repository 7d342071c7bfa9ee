// The bridge that lets one header of math compile both as C++ (templates over the real type:
// double on the CPU, through GLM) and as GLSL (float). Included by the shared math headers
// (SqCellShapes.h, SqRayBox.h); see Documentation/ARCHITECTURE.md, "Where the CPU and the GPU
// mirror each other".
//   SQ_REAL_FUNCTION   before a function: `template <class Real> inline` in C++, nothing in GLSL
//   Real, SqVec3       the real type and its 3-vector (float and vec3 in GLSL)
//   SQ_OUT(T)          an out parameter: T& in C++, out T in GLSL
//   SQ_OUT_ARRAY(T, name, n)  an out array parameter
//   SQ_REAL_MAX        the largest finite Real
// In C++ the functions live in namespace sq::shared, with min, max and abs from std.
#ifndef SQ_LANGUAGE_H
#define SQ_LANGUAGE_H

#ifdef __cplusplus
#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/vec3.hpp>

#define SQ_REAL_FUNCTION template <class Real> inline
#define SqVec3 glm::vec<3, Real>
#define SQ_OUT(T) T&
#define SQ_OUT_ARRAY(T, name, n) T (&name)[n]
#define SQ_REAL_MAX (std::numeric_limits<Real>::max())
#define SQ_SHARED_BEGIN                                                                            \
  namespace sq::shared                                                                             \
  {                                                                                                \
  using std::abs;                                                                                  \
  using std::max;                                                                                  \
  using std::min;
#define SQ_SHARED_END }
#else
#define SQ_REAL_FUNCTION
#define Real float
#define SqVec3 vec3
#define SQ_OUT(T) out T
#define SQ_OUT_ARRAY(T, name, n) out T name[n]
#define SQ_REAL_MAX 3.0e38
#define SQ_SHARED_BEGIN
#define SQ_SHARED_END
#endif

#endif // SQ_LANGUAGE_H
