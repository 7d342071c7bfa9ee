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
//
// The traversal's headers (SqTraversalTypes.h, SqCellExits.h, SqCellSearch.h, SqSegments.h,
// SqRayLoops.h) add what control flow over the mesh needs (Documentation/ARCHITECTURE.md, "Where
// the CPU and the GPU mirror each other"):
//   SQ_TRAVERSAL_BEGIN/END  C++: namespace sq::traversal, where Real is double (the CPU traverses
//                      in double, the GPU in float) and GLSL's words (uint, ivec2, cross, all, ...)
//                      mean GLM's and std's (with SQ_TRAVERSAL_IN_FLOAT: sq::traversal_float, float)
//   SQ_SCENE_FUNCTION  before a function that reads the scene (the mesh, the query, the sampler):
//                      `template <class Scene> inline` in C++, nothing in GLSL; SQ_SCENE_HOT and
//                      SQ_SCENE_COLD the same always inlined, or kept out of line as a cold path
//   SQ_SCENE_PARAM, SQ_SCENE  its parameter and argument: `const Scene& scene,` and `scene,` in C++
//                      (SQ_SCENE_ONLY: `scene`, the only argument)
//                      (traversal/CpuScene.h: accessors over MeshGeometry, Embree's query,
//                      the double-precision sampler), nothing in GLSL (Traversal.glsl's accessors
//                      over the buffers, the shader's query, the float sampler)
//   SQ_K(name)         a kernel's constant: Scene::name in C++ (from the kernel's template
//                      arguments), the specialization constant `name` in GLSL (Bindings.glsl)
//   SQ_INIT(value)     a struct member's initial value: ` = value` in C++, nothing in GLSL
//   SqIndex            a sample's index along the ray: std::int64_t in C++, int in GLSL
#ifndef SQ_LANGUAGE_H
#define SQ_LANGUAGE_H

#ifdef __cplusplus
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <glm/common.hpp>
#include <glm/exponential.hpp>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <glm/vector_relational.hpp>

#define SQ_REAL_FUNCTION template <class Real> inline
// A function of a few operations called once per sample: GCC left the step table's lookup out of
// the sample loop (a call per sample; Bench/RESULTS.md, "The step table's lookup inlined").
#define SQ_REAL_FUNCTION_PER_SAMPLE template <class Real> inline __attribute__((always_inline))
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
  using vec2 = glm::vec2;                                                                          \
  using vec3 = glm::vec3;                                                                          \
  using vec4 = glm::vec4;                                                                          \
  using uint = std::uint32_t;                                                                      \
  using uvec3 = glm::uvec3;                                                                        \
  using uvec4 = glm::uvec4;                                                                        \
  using ivec4 = glm::ivec4;
#define SQ_SHARED_END }
// The float path: a translation unit that defines SQ_TRAVERSAL_IN_FLOAT before it includes the
// traversal's headers compiles them in float, as the GPU does, into namespace sq::traversal_float
// (the test of what the cores mirror, Testing/Cxx/FloatPath.cxx).
#ifdef SQ_TRAVERSAL_IN_FLOAT
#define SQ_TRAVERSAL_NAMESPACE traversal_float
#define SQ_TRAVERSAL_REAL float
#else
#define SQ_TRAVERSAL_NAMESPACE traversal
#define SQ_TRAVERSAL_REAL double
#endif
#define SQ_TRAVERSAL_BEGIN                                                                         \
  namespace sq::SQ_TRAVERSAL_NAMESPACE                                                             \
  {                                                                                                \
  using namespace ::sq::shared;                                                                    \
  using Real = SQ_TRAVERSAL_REAL;                                                                  \
  using uint = std::uint32_t;                                                                      \
  using ivec2 = glm::ivec2;                                                                        \
  using ivec3 = glm::ivec3;                                                                        \
  using uvec2 = glm::uvec2;                                                                        \
  using uvec3 = glm::uvec3;                                                                        \
  using glm::all;                                                                                  \
  using glm::cross;                                                                                \
  using glm::greaterThanEqual;                                                                     \
  using glm::lessThanEqual;                                                                        \
  using glm::normalize;                                                                            \
  using std::isinf;                                                                                \
  using std::isnan;
#define SQ_TRAVERSAL_END }
#define SQ_SCENE_FUNCTION template <class Scene> inline
#if defined(__GNUC__)
#define SQ_SCENE_HOT template <class Scene> __attribute__((always_inline)) inline
#define SQ_SCENE_COLD template <class Scene> __attribute__((noinline, cold))
#else
#define SQ_SCENE_HOT template <class Scene> inline
#define SQ_SCENE_COLD template <class Scene>
#endif
#define SQ_SCENE_PARAM const Scene& scene,
#define SQ_SCENE scene,
#define SQ_SCENE_ONLY scene
#define SQ_K(name) Scene::name
#define SQ_INIT(value) = value
#define SqIndex std::int64_t
#else
#define SQ_REAL_FUNCTION
#define SQ_REAL_FUNCTION_PER_SAMPLE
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
#define SQ_TRAVERSAL_BEGIN
#define SQ_TRAVERSAL_END
#define SQ_SCENE_FUNCTION
#define SQ_SCENE_HOT
#define SQ_SCENE_COLD
#define SQ_SCENE_PARAM
#define SQ_SCENE
#define SQ_SCENE_ONLY
#define SQ_K(name) name
#define SQ_INIT(value)
#define SqIndex int
#endif

#endif // SQ_LANGUAGE_H
