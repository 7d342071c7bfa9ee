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

/// A piece no thicker than this optical depth at either end is thin (thinPieceWeights).
#define SQ_THIN_PIECE_DEPTH 0.0625f

/// For a thin piece (optical depths a, b at most SQ_THIN_PIECE_DEPTH): (1 - M, M - T, 1 - T)
/// from their Taylor series, exp(-phi) expanded and integrated term by term over the piece,
/// with phi(v) = a v + (b - a) v^2 / 2 (PreIntegration.h). Taken to fourth order: the series
/// alternate with falling terms, so the error is below the first omitted term, whose largest
/// relative size at depth 1/16 is 6e-8 (M - T at b = 0: 437 a^5 / 2661120 against a / 6),
/// below float's rounding (the coefficients are the expansion's, done by computer algebra;
/// PreIntegration.ThinPieceWeightsKeepTheirDigits checks them against quadrature). Each weight
/// comes out directly, not as 1 minus a number near 1, so a thin piece keeps its digits: over
/// depths 1e-7 to 1/16 the table's 1 - M is off by up to 186% of itself and float's
/// 1 - exp(-x) by 24%, the series by 2.4e-7. Nearly every piece of a well-resolved mesh is thin
/// (99.9% of bluntfin_tet's under sq-render's default view), and the series is cheaper too.
SQ_FUNCTION vec3 thinPieceWeights(float a, float b)
{
  const float a2 = a * a, b2 = b * b, ab = a * b;
  const float oneMinusM = (2.0f * a + b) * (1.0f / 6.0f) - (8.0f * a2 + 9.0f * ab + 3.0f * b2) * (1.0f / 120.0f) +
    (a * (16.0f * a2 + 29.0f * ab) + b * (20.0f * ab + 5.0f * b2)) * (1.0f / 1680.0f) -
    (a2 * (128.0f * a2 + 325.0f * ab + 345.0f * b2) + b2 * (175.0f * ab + 35.0f * b2)) * (1.0f / 120960.0f);
  const float mMinusT = (a + 2.0f * b) * (1.0f / 6.0f) - (7.0f * a2 + 21.0f * ab + 12.0f * b2) * (1.0f / 120.0f) +
    (a * (19.0f * a2 + 76.0f * ab) + b * (85.0f * ab + 30.0f * b2)) * (1.0f / 1680.0f) -
    (a2 * (187.0f * a2 + 935.0f * ab + 1545.0f * b2) + b2 * (1085.0f * ab + 280.0f * b2)) * (1.0f / 120960.0f);
  const float s = 0.5f * (a + b);
  const float oneMinusT = s * (1.0f - s * (0.5f - s * (1.0f / 6.0f - s * (1.0f / 24.0f))));
  return vec3(oneMinusM, mMinusT, oneMinusT);
}

/// One linear piece of length `len` from knot value v0 to v1 (rgb, tau): transparency
/// T = exp(-(tau0 + tau1) len / 2) and emission E = c0 - c1 T + (c1 - c0) M
/// = c0 (1 - M) + c1 (M - T), behind `gathered`.
SQ_FUNCTION vec4 compositeLinearPiece(SQ_BUFFER(float, preIntegration) vec4 v0, vec4 v1, float len, vec4 gathered)
{
  const float a = v0.w * len, b = v1.w * len;
  const vec3 c0 = vec3(v0), c1 = vec3(v1);
  vec3 emission;
  float opacity;
  if (max(a, b) <= SQ_THIN_PIECE_DEPTH)
  {
    const vec3 w = thinPieceWeights(a, b);
    emission = c0 * w.x + c1 * w.y;
    opacity = w.z;
  }
  else
  {
    const float transparency = exp(-0.5f * (a + b));
    const float m = lookupPreIntegral(SQ_PASS(preIntegration) a, b);
    emission = c0 - c1 * transparency + (c1 - c0) * m;
    opacity = 1.0f - transparency;
  }
  return gathered + (1.0f - gathered.a) * vec4(emission, opacity);
}

/// The transfer function's value (rgb, tau) at table coordinate x in knot interval `interval`
/// (its inverse width in the knot's position.y: a product instead of a division).
SQ_FUNCTION vec4 transferValueAt(SQ_BUFFER(TransferKnot, transferKnots) float x, int interval)
{
  const vec4 knot = transferKnots[interval].position;
  const float f = clamp((x - knot.x) * knot.y, 0.0f, 1.0f);
  return mix(transferKnots[interval].value, transferKnots[interval + 1].value, f);
}

/// Composites behind `gathered` the segment of length `len` along which the table coordinate
/// goes linearly from x0 to x1 (tableCoordinate of SqCompositing.h): the knots strictly between
/// them cut it into linear pieces, taken in the direction of travel. Knots sit on table entries,
/// so transferIntervals gives each end's interval exactly, the number of pieces follows from the
/// two, and a knot's own value needs no interpolation: the loop has no branch on the direction
/// and no division. At least 2 knots.
SQ_FUNCTION vec4 integrateLinearSegment(SQ_BUFFER(float, preIntegration) SQ_BUFFER(TransferKnot, transferKnots)
  SQ_BUFFER(int, transferIntervals) float x0, float x1, float len, vec4 gathered)
{
  const int first = transferIntervals[int(x0)], last = transferIntervals[int(x1)];
  const vec4 v0 = transferValueAt(SQ_PASS(transferKnots) x0, first);
  const vec4 v1 = transferValueAt(SQ_PASS(transferKnots) x1, last);
  if (first == last)
    return compositeLinearPiece(SQ_PASS(preIntegration) v0, v1, len, gathered);
  // Rising, the knots crossed are first + 1 .. last; falling, first .. last + 1.
  const bool rising = last > first;
  const int step = rising ? 1 : -1;
  const int knots = rising ? last - first : first - last;
  const float lengthPerUnit = len / (x1 - x0); // x0 != x1: they lie in different intervals
  int knot = rising ? first + 1 : first;
  vec4 va = v0;
  float xa = x0;
  for (int i = 0; i < knots && gathered.a < 1.0f; ++i)
  {
    const vec4 vb = transferKnots[knot].value;
    const float xb = transferKnots[knot].position.x;
    gathered = compositeLinearPiece(SQ_PASS(preIntegration) va, vb, (xb - xa) * lengthPerUnit, gathered);
    va = vb;
    xa = xb;
    knot += step;
  }
  return compositeLinearPiece(SQ_PASS(preIntegration) va, v1, (x1 - xa) * lengthPerUnit, gathered);
}

/// Multi-component scalars (ComponentMix of TransferFunction.h): the mix of the components'
/// values v[j] (rgb, and tau or the optical depth of a step, of component j's function), as
/// VTK's unstructured-grid ray integrators mix independent components, clouds of particles of
/// their colours and densities: the densities times the component weights add, the colour is
/// their density-weighted mean. Dependent components: value and opacity take component 0's
/// colour and component 1's density; RGB and opacity the colour `direct` (components 0-2) and
/// component 3's density. Shared by sampling (SqRayLoops.h componentsEntry) and exact
/// integration (integrateComponentSegment).
SQ_FUNCTION vec4 mixComponentValues(int rule, int count, vec4 weights, SQ_IN_ARRAY(vec4, v, 4), vec3 direct)
{
  if (rule == SQ_MIX_VALUE_OPACITY)
    return vec4(vec3(v[0]), v[1].w);
  if (rule == SQ_MIX_RGB_OPACITY)
    return vec4(direct, v[3].w);
  vec3 rgb = vec3(0.0f);
  float density = 0.0f;
  for (int j = 0; j < count; ++j)
  {
    const float d = weights[j] * v[j].w;
    rgb += d * vec3(v[j]);
    density += d;
  }
  return density > 0.0f ? vec4(rgb / density, density) : vec4(0.0f);
}

/// Whether the mix reads component j's function (RGB and opacity reads only component 3's).
SQ_FUNCTION bool mixReadsComponent(int rule, int j)
{
  return rule != SQ_MIX_RGB_OPACITY || j == 3;
}

/// Component j's next knot crossed from interval `interval` towards interval `last`, as the
/// fraction u of the segment where its table coordinate x0 + u (x1 - x0) meets it; 2 where none.
SQ_FUNCTION float nextComponentKnot(SQ_BUFFER(TransferKnot, transferKnots) int interval, int last, float x0, float x1)
{
  if (interval == last)
    return 2.0f;
  const int knot = last > interval ? interval + 1 : interval;
  return (transferKnots[knot].position.x - x0) / (x1 - x0);
}

/// Exact integration of multi-component scalars: composites behind `gathered` the segment of
/// length `len` along which every component goes linearly, component j's table coordinate from
/// x0[j] to x1[j] (tableCoordinate of its table) and the direct colour from rgb0 to rgb1 (RGB
/// and opacity). The knots of all components' functions cut the segment into pieces on which
/// each component's value is linear (a k-way merge along the segment, VTK's linear and partial
/// pre-integration integrators' cut); each piece is composited in closed form
/// (compositeLinearPiece) between the mixes at its ends. Exact in opacity; the colour of
/// independent components, a ratio of linear functions inside a piece, is taken linear between
/// its ends' mixes as VTK's integrators take it. Component j's knots start at knotFirst[j] of
/// transferKnots, its table's intervals at entryFirst[j] of transferIntervals.
SQ_FUNCTION vec4 integrateComponentSegment(SQ_BUFFER(float, preIntegration) SQ_BUFFER(TransferKnot, transferKnots)
  SQ_BUFFER(int, transferIntervals) int rule, int count, vec4 weights, vec4 x0, vec4 x1, ivec4 knotFirst,
  ivec4 entryFirst, vec3 rgb0, vec3 rgb1, float len, vec4 gathered)
{
  int interval[4];
  int last[4];
  float next[4];
  vec4 v[4];
  int crossings = 0;
  for (int j = 0; j < 4; ++j)
  {
    interval[j] = 0;
    last[j] = 0;
    next[j] = 2.0f;
    v[j] = vec4(0.0f);
    if (j < count && mixReadsComponent(rule, j))
    {
      interval[j] = knotFirst[j] + transferIntervals[entryFirst[j] + int(x0[j])];
      last[j] = knotFirst[j] + transferIntervals[entryFirst[j] + int(x1[j])];
      next[j] = nextComponentKnot(SQ_PASS(transferKnots) interval[j], last[j], x0[j], x1[j]);
      v[j] = transferValueAt(SQ_PASS(transferKnots) x0[j], interval[j]);
      crossings += abs(last[j] - interval[j]);
    }
  }
  vec4 va = mixComponentValues(rule, count, weights, v, rgb0);
  float u = 0.0f;
  for (int i = 0; i <= crossings && gathered.a < 1.0f; ++i)
  {
    // The nearest knot ahead of any component, or the segment's end.
    int crossing = -1;
    float ub = 1.0f;
    for (int j = 0; j < 4; ++j)
    {
      if (next[j] < ub)
      {
        ub = next[j];
        crossing = j;
      }
    }
    if (crossing >= 0)
      interval[crossing] += last[crossing] > interval[crossing] ? 1 : -1;
    for (int j = 0; j < 4; ++j)
    {
      if (j < count && mixReadsComponent(rule, j))
        v[j] = transferValueAt(SQ_PASS(transferKnots) x0[j] + ub * (x1[j] - x0[j]), interval[j]);
    }
    const vec4 vb = mixComponentValues(rule, count, weights, v, mix(rgb0, rgb1, ub));
    gathered = compositeLinearPiece(SQ_PASS(preIntegration) va, vb, (ub - u) * len, gathered);
    if (crossing < 0)
      break;
    next[crossing] = nextComponentKnot(SQ_PASS(transferKnots) interval[crossing], last[crossing], x0[crossing], x1[crossing]);
    u = ub;
    va = vb;
  }
  return gathered;
}

SQ_SHARED_END

#endif // SQ_PRE_INTEGRATION_H
