// The linear cells' shape functions, their derivatives, the parametric centre and domain: one
// definition for the CPU (CellGeometry.cxx, CellSampler.h, in double) and the GPU
// (Traversal.glsl, in float). The functions are VTK's (vtkTetra, vtkHexahedron, vtkWedge,
// vtkPyramid::InterpolationFunctions and InterpolationDerivs), with VTK's vertex order.
#ifndef SQ_CELL_SHAPES_H
#define SQ_CELL_SHAPES_H

#include "SqLanguage.h"

// Cell shape ids (sq::CellShape in Mesh.h has the same values).
#define SQ_SHAPE_TETRAHEDRON 0
#define SQ_SHAPE_HEXAHEDRON 1
#define SQ_SHAPE_WEDGE 2
#define SQ_SHAPE_PYRAMID 3

SQ_SHARED_BEGIN

#ifdef __cplusplus
inline
#endif
int vertexCount(int shape)
{
  return shape == SQ_SHAPE_TETRAHEDRON ? 4 : shape == SQ_SHAPE_HEXAHEDRON ? 8 : shape == SQ_SHAPE_WEDGE ? 6 : 5;
}

/// The interpolation weights of the cell's vertices at parametric point pc.
SQ_REAL_FUNCTION void shapeFunctions(int shape, SqVec3 pc, SQ_OUT_ARRAY(Real, w, 8))
{
  const Real r = pc.x, s = pc.y, t = pc.z;
  const Real rm = Real(1) - r, sm = Real(1) - s, tm = Real(1) - t;
  for (int i = 0; i < 8; ++i)
    w[i] = Real(0);
  if (shape == SQ_SHAPE_TETRAHEDRON)
  {
    w[0] = Real(1) - r - s - t; w[1] = r; w[2] = s; w[3] = t;
  }
  else if (shape == SQ_SHAPE_HEXAHEDRON)
  {
    w[0] = rm * sm * tm; w[1] = r * sm * tm; w[2] = r * s * tm; w[3] = rm * s * tm;
    w[4] = rm * sm * t;  w[5] = r * sm * t;  w[6] = r * s * t;  w[7] = rm * s * t;
  }
  else if (shape == SQ_SHAPE_WEDGE)
  {
    w[0] = (Real(1) - r - s) * tm; w[1] = r * tm; w[2] = s * tm;
    w[3] = (Real(1) - r - s) * t;  w[4] = r * t;  w[5] = s * t;
  }
  else // pyramid
  {
    w[0] = rm * sm * tm; w[1] = r * sm * tm; w[2] = r * s * tm; w[3] = rm * s * tm; w[4] = t;
  }
}

/// Derivatives of the shape functions with respect to (r, s, t): d[i] = dN_i/d(r, s, t).
SQ_REAL_FUNCTION void shapeDerivatives(int shape, SqVec3 pc, SQ_OUT_ARRAY(SqVec3, d, 8))
{
  const Real r = pc.x, s = pc.y, t = pc.z;
  const Real rm = Real(1) - r, sm = Real(1) - s, tm = Real(1) - t;
  for (int i = 0; i < 8; ++i)
    d[i] = SqVec3(Real(0));
  if (shape == SQ_SHAPE_TETRAHEDRON)
  {
    d[0] = SqVec3(-1, -1, -1); d[1] = SqVec3(1, 0, 0); d[2] = SqVec3(0, 1, 0); d[3] = SqVec3(0, 0, 1);
  }
  else if (shape == SQ_SHAPE_HEXAHEDRON)
  {
    d[0] = SqVec3(-sm * tm, -rm * tm, -rm * sm); d[1] = SqVec3(sm * tm, -r * tm, -r * sm);
    d[2] = SqVec3(s * tm, r * tm, -r * s);       d[3] = SqVec3(-s * tm, rm * tm, -rm * s);
    d[4] = SqVec3(-sm * t, -rm * t, rm * sm);    d[5] = SqVec3(sm * t, -r * t, r * sm);
    d[6] = SqVec3(s * t, r * t, r * s);          d[7] = SqVec3(-s * t, rm * t, rm * s);
  }
  else if (shape == SQ_SHAPE_WEDGE)
  {
    const Real u = Real(1) - r - s;
    d[0] = SqVec3(-tm, -tm, -u); d[1] = SqVec3(tm, 0, -r); d[2] = SqVec3(0, tm, -s);
    d[3] = SqVec3(-t, -t, u);    d[4] = SqVec3(t, 0, r);   d[5] = SqVec3(0, t, s);
  }
  else // pyramid
  {
    d[0] = SqVec3(-sm * tm, -rm * tm, -rm * sm); d[1] = SqVec3(sm * tm, -r * tm, -r * sm);
    d[2] = SqVec3(s * tm, r * tm, -r * s);       d[3] = SqVec3(-s * tm, rm * tm, -rm * s);
    d[4] = SqVec3(0, 0, 1);
  }
}

/// Where Newton's iteration starts: the cell's parametric centre.
SQ_REAL_FUNCTION SqVec3 parametricCenter(int shape)
{
  return shape == SQ_SHAPE_TETRAHEDRON ? SqVec3(Real(0.25))
    : shape == SQ_SHAPE_HEXAHEDRON     ? SqVec3(Real(0.5))
    : shape == SQ_SHAPE_WEDGE          ? SqVec3(Real(1) / Real(3), Real(1) / Real(3), Real(0.5))
                                       : SqVec3(Real(0.5), Real(0.5), Real(0.2));
}

/// pc clamped into the cell's parametric domain: the unit cube, and the simplex r + s (+ t) <= 1
/// for wedges (tetrahedra), projected by scaling towards the origin vertex.
SQ_REAL_FUNCTION SqVec3 clampToParametricDomain(int shape, SqVec3 pc)
{
  SqVec3 c = SqVec3(min(max(pc.x, Real(0)), Real(1)), min(max(pc.y, Real(0)), Real(1)),
    min(max(pc.z, Real(0)), Real(1)));
  const Real sum = shape == SQ_SHAPE_TETRAHEDRON ? c.x + c.y + c.z : c.x + c.y;
  if ((shape == SQ_SHAPE_TETRAHEDRON || shape == SQ_SHAPE_WEDGE) && sum > Real(1))
  {
    c.x /= sum;
    c.y /= sum;
    if (shape == SQ_SHAPE_TETRAHEDRON)
      c.z /= sum;
  }
  return c;
}

SQ_SHARED_END

#endif // SQ_CELL_SHAPES_H
