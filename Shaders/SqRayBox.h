// Where a ray meets an axis-aligned box (the slab test) and a clipping plane's half-space: one
// definition for the CPU (SqRayLoops.h clipRay, in double) and the GPU (the same, in float).
#ifndef SQ_RAY_BOX_H
#define SQ_RAY_BOX_H

#include "SqLanguage.h"

SQ_SHARED_BEGIN

/// The part [tEnter, tExit] of the ray origin + t direction, t >= 0, inside the box [lower,
/// upper]; false when the ray misses it. A zero direction component keeps the slab only when
/// the origin lies in it.
SQ_REAL_FUNCTION bool clipToBox(SqVec3 origin, SqVec3 direction, SqVec3 lower, SqVec3 upper,
  SQ_OUT(Real) tEnter, SQ_OUT(Real) tExit)
{
  tEnter = Real(0);
  tExit = SQ_REAL_MAX;
  for (int axis = 0; axis < 3; ++axis)
  {
    const Real o = origin[axis], d = direction[axis];
    if (d == Real(0))
    {
      if (o < lower[axis] || o > upper[axis])
        return false;
      continue;
    }
    Real t0 = (lower[axis] - o) / d, t1 = (upper[axis] - o) / d;
    if (t0 > t1)
    {
      const Real swap = t0;
      t0 = t1;
      t1 = swap;
    }
    tEnter = max(tEnter, t0);
    tExit = min(tExit, t1);
  }
  return tEnter <= tExit;
}

/// Cuts [tEnter, tExit] of the ray origin + t direction to the half-space dot(normal, x) +
/// offset >= 0 (a clipping plane keeps the side its normal points to, as in VTK); false when
/// nothing of the ray is left. A ray parallel to the plane is kept or dropped whole.
SQ_REAL_FUNCTION bool clipToHalfSpace(SqVec3 origin, SqVec3 direction, SqVec3 normal, Real offset,
  SQ_INOUT(Real) tEnter, SQ_INOUT(Real) tExit)
{
  const Real along = dot(normal, direction);
  const Real height = dot(normal, origin) + offset; // where the origin is: >= 0 kept
  if (along == Real(0))
    return height >= Real(0) && tEnter <= tExit;
  const Real t = -height / along;
  if (along > Real(0))
    tEnter = max(tEnter, t);
  else
    tExit = min(tExit, t);
  return tEnter <= tExit;
}

/// Whether `p` lies outside the box [lower, upper] (on its boundary is inside). A query from
/// there is in no cell: every cell lies in its vertices' convex hull, inside the box of the
/// rendered cells, so the closest face it hits is where the ray enters the mesh and the tie rule
/// (an exit face at the same distance) has nothing to decide: an exit face there belongs to a
/// cell the ray only touches.
SQ_REAL_FUNCTION bool outsideBox(SqVec3 p, SqVec3 lower, SqVec3 upper)
{
  for (int axis = 0; axis < 3; ++axis)
  {
    if (p[axis] < lower[axis] || p[axis] > upper[axis])
      return true;
  }
  return false;
}

SQ_SHARED_END

#endif // SQ_RAY_BOX_H
