// One sample's way into the pixel: the step table lookup, the opacity of an optical depth,
// gradient shading, front-to-back compositing, and adaptive sampling's macrocell stepping. One
// definition for the CPU (SqRayLoops.h, TransferFunction.h, Macrocells.cxx, RenderTypes.cxx)
// and the GPU (Traversal.glsl).
#ifndef SQ_COMPOSITING_H
#define SQ_COMPOSITING_H

#include "SqLanguage.h"

SQ_SHARED_BEGIN

/// Where `value` falls in a table whose entry 0 is scalarMin: the fractional entry index,
/// clamped to [0, lastEntry] (outside the range the table holds its end values).
SQ_REAL_FUNCTION Real tableCoordinate(Real value, Real scalarMin, Real entriesPerUnit, Real lastEntry)
{
  return min(max((value - scalarMin) * entriesPerUnit, Real(0)), lastEntry);
}

/// The step table (StepTable of TransferFunction.h) at fractional entry x: rgb (not
/// premultiplied) and the opacity (or optical depth) of one step, linear between entries; the
/// table starts at entry `first` of the buffer (ComponentStepTables: one table per component).
SQ_REAL_FUNCTION_PER_SAMPLE vec4 lookupStepTable(SQ_BUFFER(vec4, stepTable) Real x, int lastEntry, int first)
{
  const int i = int(x);
  const int j = min(i + 1, lastEntry);
  return mix(stepTable[first + i], stepTable[first + j], float(x - Real(i)));
}

/// 1 - exp(-depth), the opacity of an optical depth, without the cancellation of small depths:
/// below 0.1 the Taylor series to the 5th power in Horner form (the first term left out is
/// depth^6 / 720, under 1.4e-8 of the result there), above it float's 1 - exp(-depth), whose
/// rounding is at most 1.2e-6 of the result.
SQ_FUNCTION float opacityOfDepth(float depth)
{
  if (depth < 0.1f)
    return depth * (1.0f - depth * (0.5f - depth * (1.0f / 6.0f - depth * (1.0f / 24.0f - depth / 120.0f))));
  return 1.0f - exp(-depth);
}

/// Gradient shading (Shading of RenderTypes.h), k = (ambient, diffuse, specular, specular
/// power): the lit colour of a sample of colour c is ambientLight + the sum of lightTerm over
/// the lights, clamped to [0, 1]. Where the gradient is zero or not finite, ambient light only.
SQ_FUNCTION vec3 ambientLight(vec3 c, vec4 k)
{
  return k.x * c;
}

/// One light's part, two-sided as VTK's volume shading (the gradient's sign is no side of a
/// surface): diffuse k.y |n . L| times the light's diffuse colour times c, and specular
/// k.z |n . H|^k.w times its specular colour (Blinn-Phong), with n the unit gradient, L the
/// unit direction to the light, V the unit direction to the viewer and H the half vector of L
/// and V. A headlight has L = V, so |n . H| = |n . V|.
SQ_FUNCTION vec3 lightTerm(vec3 c, vec3 normal, vec3 toViewer, vec3 toLight, vec3 diffuse, vec3 specular, vec4 k)
{
  const vec3 halfway = toLight + toViewer;
  const float span = length(halfway);
  const float facing = span > 0.0f ? abs(dot(normal, halfway)) / span : 0.0f;
  return k.y * abs(dot(normal, toLight)) * diffuse * c + k.z * pow(facing, k.w) * specular;
}

/// Front-to-back compositing: a sample of colour rgb and opacity alpha behind the premultiplied
/// colour `gathered` so far.
SQ_FUNCTION vec4 compositeBehind(vec4 gathered, vec3 rgb, float alpha)
{
  const float weight = (1.0f - gathered.a) * alpha;
  return gathered + vec4(weight * rgb, weight);
}

/// Adaptive sampling (Macrocells.h): the macrocell holding p, clamped into the grid of `dims`
/// macrocells of `size` from `lower`, as whole-number coordinates.
SQ_REAL_FUNCTION SqVec3 macrocellOf(SqVec3 p, SqVec3 lower, SqVec3 size, SqVec3 dims)
{
  SqVec3 c;
  for (int axis = 0; axis < 3; ++axis)
    c[axis] = min(max(floor((p[axis] - lower[axis]) / size[axis]), Real(0)), dims[axis] - Real(1));
  return c;
}

/// Where the ray origin + t direction leaves macrocell c (not before t, the ray's distance at
/// the point that found c).
SQ_REAL_FUNCTION Real macrocellExit(SqVec3 origin, SqVec3 direction, SqVec3 lower, SqVec3 size, SqVec3 c, Real t)
{
  Real exit = SQ_REAL_MAX;
  for (int axis = 0; axis < 3; ++axis)
  {
    const Real d = direction[axis];
    if (d != Real(0))
    {
      const Real bound = lower[axis] + (c[axis] + (d > Real(0) ? Real(1) : Real(0))) * size[axis];
      exit = min(exit, (bound - origin[axis]) / d);
    }
  }
  return max(exit, t);
}

/// Exact integration of a curved cell (SqRayLoops.h traceSegments): how many linear pieces its
/// segment needs. The midpoint's distance d from the straight line between the end values, for
/// a quadratic, shrinks to d / n^2 on n equal pieces; n is chosen so that d / n^2 <= tolerance,
/// at most 16.
SQ_FUNCTION int curvedSegmentPieces(float v0, float vMid, float v1, float tolerance)
{
  const float d = abs(vMid - 0.5f * (v0 + v1));
  return d > tolerance ? int(min(16.0f, ceil(sqrt(d / tolerance)))) : 1;
}

SQ_SHARED_END

#endif // SQ_COMPOSITING_H
