// Interpolation inside one linear cell: the cell's map and its Jacobian, Newton's inversion of
// the map, the interpolated value and its gradient. One definition for the CPU (CellGeometry.cxx,
// CellSampler.h, in double) and the GPU (Traversal.glsl, in float); the tolerances are the
// caller's (double and float need different ones, CellGeometry.h and Traversal.glsl say which).
#ifndef SQ_INTERPOLATION_H
#define SQ_INTERPOLATION_H

#include "SqCellShapes.h"

SQ_SHARED_BEGIN

/// The Jacobian of the cell's map x(pc) = sum_i N_i(pc) x_i, columns dx/dr, dx/ds, dx/dt, from
/// the shape functions' derivatives at pc (shapeDerivatives).
SQ_REAL_FUNCTION SqMat3 cellJacobian(int shape, SQ_IN_ARRAY(SqVec3, vertices, 8), SQ_IN_ARRAY(SqVec3, derivatives, 8))
{
  SqMat3 jacobian = SqMat3(Real(0));
  for (int i = 0; i < vertexCount(shape); ++i)
  {
    jacobian[0] += derivatives[i].x * vertices[i];
    jacobian[1] += derivatives[i].y * vertices[i];
    jacobian[2] += derivatives[i].z * vertices[i];
  }
  return jacobian;
}

/// The cell's map x(r, s, t) = sum_i N_i(r, s, t) x_i written in monomials,
///   x = c[0] + r c[1] + s c[2] + t c[3] + rs c[4] + rt c[5] + st c[6] + rst c[7]:
/// every linear shape's functions (shapeFunctions) have degree at most one in each of r, s and t
/// (the hexahedron's trilinear ones; the wedge's (1 - r - s)(1 - t), r t, ...; the pyramid's
/// bilinear base times 1 - t, and t; the tetrahedron's linear ones), so expanding them gives the
/// coefficients as sums of vertices, zero where the shape has no such term. Newton's iteration
/// then evaluates the map and its Jacobian from these eight vectors instead of eight shape
/// functions and their 24 derivatives at every iterate (a third of the arithmetic), and a caller
/// that inverts many points in one cell (CellSampler) computes them once.
SQ_REAL_FUNCTION void cellMapCoefficients(int shape, SQ_IN_ARRAY(SqVec3, v, 8), SQ_OUT_ARRAY(SqVec3, c, 8))
{
  for (int i = 0; i < 8; ++i)
    c[i] = SqVec3(Real(0));
  c[0] = v[0];
  c[1] = v[1] - v[0];
  if (shape == SQ_SHAPE_TETRAHEDRON)
  {
    c[2] = v[2] - v[0];
    c[3] = v[3] - v[0];
  }
  else if (shape == SQ_SHAPE_HEXAHEDRON)
  {
    c[2] = v[3] - v[0];
    c[3] = v[4] - v[0];
    c[4] = v[0] - v[1] + v[2] - v[3];
    c[5] = v[0] - v[1] - v[4] + v[5];
    c[6] = v[0] - v[3] - v[4] + v[7];
    c[7] = v[1] - v[0] - v[2] + v[3] + v[4] - v[5] + v[6] - v[7];
  }
  else if (shape == SQ_SHAPE_WEDGE)
  {
    c[2] = v[2] - v[0];
    c[3] = v[3] - v[0];
    c[5] = v[0] - v[1] - v[3] + v[4];
    c[6] = v[0] - v[2] - v[3] + v[5];
  }
  else // pyramid
  {
    c[2] = v[3] - v[0];
    c[3] = v[4] - v[0];
    c[4] = v[0] - v[1] + v[2] - v[3];
    c[5] = v[0] - v[1];
    c[6] = v[0] - v[3];
    c[7] = v[1] - v[0] - v[2] + v[3];
  }
}

/// Newton's iteration for the parametric point of p in the cell whose map has the monomial
/// coefficients c (cellMapCoefficients), from `start`. Stops when the error left after an update
/// is under `tolerance` (parametric units, so relative to the cell size: `converged`): where the
/// update u_k itself is, or where the updates contract, q = u_k / u_k-1 < 1, and the error they
/// leave, at most u_k q / (1 - q) while the contraction does not slow (Newton's only quickens
/// near the root), is: u_k^2 < tolerance (u_k-1 - u_k). That saves the last iteration where the
/// updates fall fast (1e-4, then 1e-8: the bound is 1e-12) and none where they fall slowly
/// (Deuflhard, "Newton Methods for Nonlinear Problems", 2004, section 2.1: contraction-based
/// error estimates). Newton's quadratic estimate, u_k^3 / u_k-1^2, stops sooner still but left
/// 4e-9 on a pyramid before its convergence turned quadratic. The contraction's stop is taken
/// where `stopOnContraction` asks (the CPU); the GPU passes false, a constant its compiler folds
/// away: the bound's one more live value cost NVIDIA's hybrid frame 4.5% on tetrahedra, where
/// Newton never runs (Bench/VULKAN_GPU.md, 2026-12-24, fourth session). Also stops after
/// `maxIterations`, or where the Jacobian is singular, |det J| <= singular * the product of its
/// columns' lengths (a pyramid's apex, a collapsed cell: the clamped estimate still interpolates
/// a bounded value). The iterate stays within [-0.5, 1.5]^3 so that a poor start cannot diverge;
/// the result is clamped into the parametric domain.
SQ_REAL_FUNCTION SqVec3 invertCellMapCoefficients(int shape, SQ_IN_ARRAY(SqVec3, c, 8), SqVec3 p, SqVec3 start,
  Real tolerance, Real singular, int maxIterations, bool stopOnContraction, SQ_OUT(int) iterations,
  SQ_OUT(bool) converged)
{
  SqVec3 pc = start;
  iterations = 0;
  converged = false;
  Real previousUpdate = SQ_REAL_MAX;
  for (int it = 0; it < maxIterations && !converged; ++it)
  {
    const Real r = pc.x, s = pc.y, t = pc.z;
    const Real rs = r * s, rt = r * t, st = s * t;
    const SqVec3 x = c[0] + r * c[1] + s * c[2] + t * c[3] + rs * c[4] + rt * c[5] + st * (c[6] + r * c[7]);
    // The Jacobian's columns dx/dr, dx/ds, dx/dt, differentiating the monomials.
    const SqVec3 a = c[1] + s * c[4] + t * c[5] + st * c[7];
    const SqVec3 b = c[2] + r * c[4] + t * c[6] + rt * c[7];
    const SqVec3 d = c[3] + r * c[5] + s * c[6] + rs * c[7];
    iterations = it + 1;
    // J^-1 (p - x) by Cramer's rule on J's columns a, b, d: the rows of J^-1 are b x d, d x a,
    // a x b over det J = a . (b x d), one determinant for the singularity test and the solve.
    const SqVec3 bd = cross(b, d), da = cross(d, a), ab = cross(a, b);
    const Real det = dot(a, bd);
    const Real scale = length(a) * length(b) * length(d);
    if (!(abs(det) > singular * scale))
      break;
    const SqVec3 residual = p - x;
    const SqVec3 update = SqVec3(dot(residual, bd), dot(residual, da), dot(residual, ab)) / det;
    pc = clamp(pc + update, SqVec3(Real(-0.5)), SqVec3(Real(1.5)));
    const Real size = max(abs(update.x), max(abs(update.y), abs(update.z)));
    converged = size < tolerance;
    if (stopOnContraction) // a branch, not a term of ||: the GPU's false removes it whole
      converged = converged || (it > 0 && size < previousUpdate && size * size < tolerance * (previousUpdate - size));
    previousUpdate = size;
  }
  return clampToParametricDomain(shape, pc);
}

/// invertCellMapCoefficients from the cell's vertices.
SQ_REAL_FUNCTION SqVec3 invertCellMap(int shape, SQ_IN_ARRAY(SqVec3, vertices, 8), SqVec3 p, SqVec3 start,
  Real tolerance, Real singular, int maxIterations, bool stopOnContraction, SQ_OUT(int) iterations,
  SQ_OUT(bool) converged)
{
  SqVec3 c[8];
  cellMapCoefficients(shape, vertices, c);
  return invertCellMapCoefficients(shape, c, p, start, tolerance, singular, maxIterations, stopOnContraction, iterations,
    converged);
}

/// Whether a hexahedron's or a wedge's map, given in monomials (cellMapCoefficients), is affine
/// (a parallelepiped, every cell of a box grid or a voxel; a prism whose top is its base
/// translated, a straight extrusion): then x(r, s, t) = c[0] + r c[1] + s c[2] + t c[3], the
/// coefficients of rs, rt, st and rst (the twist: for VTK's hexahedron x0 - x1 + x2 - x3,
/// x0 - x1 - x4 + x5, x0 - x3 - x4 + x7 and x1 - x0 - x2 + x3 + x4 - x5 + x6 - x7; the wedge
/// has those of rt and st alone) vanishing. Where each is within `tolerance` of the longest of the
/// edges c[1], c[2], c[3] and they are not flat (|det| above `tolerance` of their lengths'
/// product), `rows` are J^-1's rows (Cramer's rule) and the parametric point of p is
/// (rows[0] . (p - c[0]), rows[1] . (p - c[0]), rows[2] . (p - c[0])): no Newton iteration, and
/// to `tolerance` what Newton's would converge to. False for other shapes.
SQ_REAL_FUNCTION bool affineMapInverse(int shape, SQ_IN_ARRAY(SqVec3, c, 8), Real tolerance, SQ_OUT_ARRAY(SqVec3, rows, 3))
{
  if (shape != SQ_SHAPE_HEXAHEDRON && shape != SQ_SHAPE_WEDGE)
    return false;
  const SqVec3 a = c[1], b = c[2], d = c[3];
  const Real twist = max(max(dot(c[4], c[4]), dot(c[5], c[5])), max(dot(c[6], c[6]), dot(c[7], c[7])));
  // The twist first: most cells of a warped mesh stop here, before the inverse is worked out.
  if (!(twist <= tolerance * tolerance * max(dot(a, a), max(dot(b, b), dot(d, d)))))
    return false;
  rows[0] = cross(b, d);
  rows[1] = cross(d, a);
  rows[2] = cross(a, b);
  const Real det = dot(a, rows[0]);
  if (!(abs(det) > tolerance * length(a) * length(b) * length(d)))
    return false;
  rows[0] /= det;
  rows[1] /= det;
  rows[2] /= det;
  return true;
}

/// affineMapInverse from the cell's vertices.
SQ_REAL_FUNCTION bool affineCellInverse(int shape, SQ_IN_ARRAY(SqVec3, v, 8), Real tolerance, SQ_OUT_ARRAY(SqVec3, rows, 3))
{
  SqVec3 c[8];
  cellMapCoefficients(shape, v, c);
  return affineMapInverse(shape, c, tolerance, rows);
}

/// The parametric point of p in a cell whose map is affine (affineMapInverse gave `rows`; x0 its
/// vertex 0), clamped to the shape's domain as Newton's answer is.
SQ_REAL_FUNCTION SqVec3 affineParametricPoint(int shape, SQ_IN_ARRAY(SqVec3, rows, 3), SqVec3 x0, SqVec3 p)
{
  const SqVec3 r = p - x0;
  return clampToParametricDomain(shape, SqVec3(dot(rows[0], r), dot(rows[1], r), dot(rows[2], r)));
}

/// The interpolated value sum_i N_i(pc) f_i.
SQ_REAL_FUNCTION Real interpolate(int shape, SQ_IN_ARRAY(Real, values, 8), SqVec3 pc)
{
  Real w[8];
  shapeFunctions(shape, pc, w);
  Real v = Real(0);
  for (int i = 0; i < vertexCount(shape); ++i)
    v += w[i] * values[i];
  return v;
}

/// The constant gradient g of a tetrahedron's linear interpolant: the solution of
/// e_i . g = f_i - f_0 (i = 1, 2, 3; edges e_i = x_i - x_0) by Cramer's rule,
/// g = sum over cyclic (i, j, k) of (f_i - f_0) (e_j x e_k) / (e_1 . (e_2 x e_3)): three cross
/// products, a third of the work of inverting the edge matrix, and once per cell a sample
/// lands in. The determinant is six times the volume, non-zero since FaceSet drops zero-volume
/// cells.
SQ_REAL_FUNCTION SqVec3 tetrahedronGradient(SQ_IN_ARRAY(SqVec3, v, 8), SQ_IN_ARRAY(Real, f, 8))
{
  const SqVec3 e1 = v[1] - v[0], e2 = v[2] - v[0], e3 = v[3] - v[0];
  const SqVec3 n1 = cross(e2, e3), n2 = cross(e3, e1), n3 = cross(e1, e2);
  return ((f[1] - f[0]) * n1 + (f[2] - f[0]) * n2 + (f[3] - f[0]) * n3) / dot(e1, n1);
}

/// The linear interpolant of a triangle's vertex values fa, fb, fc where a ray crosses the
/// triangle's plane, its corners a, b, c given relative to a point of the ray, by the ray's own
/// barycentric weights: the signed volumes d . (b x c), d . (c x a), d . (a x b) (their sum is
/// d . ((b - a) x (c - a)), the plane's normal along the ray, so no crossing point is formed;
/// Moller and Trumbore's weights, written as triple products). Where the ray runs
/// parallel to the plane the weights are undefined: that sum is zero and so is the result's
/// denominator, which the caller excludes (a walk leaves a cell only through a face it crosses).
/// Each weight is of the corners' distance from that point times the triangle's size, their sum
/// of the size squared: a point near the crossing keeps them from cancelling.
SQ_REAL_FUNCTION Real triangleValueAlongRay(SqVec3 a, SqVec3 b, SqVec3 c, SqVec3 direction,
  Real fa, Real fb, Real fc)
{
  const Real wa = dot(direction, cross(b, c));
  const Real wb = dot(direction, cross(c, a));
  const Real wc = dot(direction, cross(a, b));
  return (wa * fa + wb * fb + wc * fc) / (wa + wb + wc);
}

/// The interpolant's gradient at parametric point pc: J^-T times the parametric gradient (the
/// chain rule on f(x(r, s, t))); zero where J is singular (a pyramid's apex).
SQ_REAL_FUNCTION SqVec3 interpolantGradient(int shape, SQ_IN_ARRAY(SqVec3, vertices, 8),
  SQ_IN_ARRAY(Real, values, 8), SqVec3 pc)
{
  SqVec3 d[8];
  shapeDerivatives(shape, pc, d);
  SqVec3 parametric = SqVec3(Real(0));
  for (int i = 0; i < vertexCount(shape); ++i)
    parametric += values[i] * d[i];
  const SqMat3 jacobian = cellJacobian(shape, vertices, d);
  if (!(abs(determinant(jacobian)) > Real(0)))
    return SqVec3(Real(0));
  return inverse(transpose(jacobian)) * parametric;
}

SQ_SHARED_END

#endif // SQ_INTERPOLATION_H
