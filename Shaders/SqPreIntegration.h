// Exact integration of a segment along which the scalar is linear, through the piecewise
// linear transfer function (Mapper/core/PreIntegration.h has the derivation and the tables).
// One definition for the CPU (PreIntegration.cxx) and the GPU (Traversal.glsl); both read the
// tables through SQ_BUFFER: preIntegration (M(a, b), SQ_PREINTEGRATION_SIZE^2 floats, a's gamma
// fastest), transferKnots (TransferKnot, SqShared.h) and transferIntervals (the knot interval of
// each table entry).
#ifndef SQ_PRE_INTEGRATION_H
#define SQ_PRE_INTEGRATION_H

#include "SqLanguage.h"
#include "SqShared.h"

SQ_SHARED_BEGIN
#ifdef __cplusplus
using gpu::TransferKnot;
#endif

/// M(a, b) for optical depths a, b >= 0: bilinear in the table, indexed by gamma = depth /
/// (depth + 1) (Moreland and Angel).
SQ_FUNCTION float lookupPreIntegral(SQ_BUFFER(float, preIntegration) float a, float b)
{
  const int size = SQ_PREINTEGRATION_SIZE;
  const float x = a / (a + 1.0f) * float(size - 1), y = b / (b + 1.0f) * float(size - 1);
  const int i = min(int(x), size - 2), j = min(int(y), size - 2);
  const float fx = x - float(i), fy = y - float(j);
  const int row = j * size + i;
  return mix(mix(preIntegration[row], preIntegration[row + 1], fx),
    mix(preIntegration[row + size], preIntegration[row + size + 1], fx), fy);
}

/// One linear piece of length `len` from knot value v0 to v1 (rgb, tau): transparency
/// T = exp(-(tau0 + tau1) len / 2) and emission E = c0 - c1 T + (c1 - c0) M, behind `gathered`.
SQ_FUNCTION vec4 compositeLinearPiece(SQ_BUFFER(float, preIntegration) vec4 v0, vec4 v1, float len, vec4 gathered)
{
  const float a = v0.w * len, b = v1.w * len;
  const float transparency = exp(-0.5f * (a + b));
  const float m = lookupPreIntegral(SQ_PASS(preIntegration) a, b);
  const vec3 c0 = vec3(v0), c1 = vec3(v1);
  const vec3 emission = c0 - c1 * transparency + (c1 - c0) * m;
  return gathered + (1.0f - gathered.a) * vec4(emission, 1.0f - transparency);
}

/// The transfer function's value (rgb, tau) at table coordinate x in knot interval `interval`.
SQ_FUNCTION vec4 transferValueAt(SQ_BUFFER(TransferKnot, transferKnots) float x, int interval)
{
  const float x0 = transferKnots[interval].position.x, x1 = transferKnots[interval + 1].position.x;
  const float f = x1 > x0 ? clamp((x - x0) / (x1 - x0), 0.0f, 1.0f) : 0.0f;
  return mix(transferKnots[interval].value, transferKnots[interval + 1].value, f);
}

/// Composites behind `gathered` the segment of length `len` along which the table coordinate
/// goes linearly from x0 to x1 (tableCoordinate of SqCompositing.h): the knots between them in
/// the direction of travel cut it into linear pieces. `knotCount` knots, at least 2.
SQ_FUNCTION vec4 integrateLinearSegment(SQ_BUFFER(float, preIntegration) SQ_BUFFER(TransferKnot, transferKnots)
  SQ_BUFFER(int, transferIntervals) float x0, float x1, float len, int knotCount, vec4 gathered)
{
  int interval = transferIntervals[int(x0)];
  vec4 va = transferValueAt(SQ_PASS(transferKnots) x0, interval);
  if (x0 == x1)
    return compositeLinearPiece(SQ_PASS(preIntegration) va, va, len, gathered);
  const bool rising = x1 > x0;
  const float inverseSpan = 1.0f / (x1 - x0);
  float xa = x0;
  // Each pass ends at x1 or at a knot, one interval further (the first pass down may end at
  // its own interval's knot): at most knotCount passes; the guard allows twice that.
  for (int guard = 0; guard < 2 * knotCount && gathered.a < 1.0f; ++guard)
  {
    float xb;
    if (rising)
    {
      xb = min(x1, transferKnots[interval + 1].position.x);
    }
    else
    {
      const float knot = transferKnots[interval].position.x;
      const bool onKnot = knot == xa && interval > 0;
      xb = max(x1, onKnot ? transferKnots[interval - 1].position.x : knot);
      if (onKnot)
        --interval;
    }
    const vec4 vb = transferValueAt(SQ_PASS(transferKnots) xb, interval);
    gathered = compositeLinearPiece(SQ_PASS(preIntegration) va, vb, len * (xb - xa) * inverseSpan, gathered);
    if (xb == x1)
      break;
    xa = xb;
    va = vb;
    if (rising)
      interval = min(interval + 1, knotCount - 2);
  }
  return gathered;
}

SQ_SHARED_END

#endif // SQ_PRE_INTEGRATION_H
