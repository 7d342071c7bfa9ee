// The tetrahedral layout of the mesh on the device (SQ_SPEC_TETRAHEDRAL_LAYOUT 1): where every
// rendered cell is a tetrahedron with its four faces and every face one triangle, the device holds
// what a walk reads, each record at its cell's or face's own index, and nothing it can recompute
// (Documentation/ARCHITECTURE.md, "The device's layouts"):
//   SQ_ARRAY_CELLS       uvec4 per cell: its four vertex ids in VTK's order; bit 31 of x set
//                        where VTK's faces of it wind into it (negative volume: FaceSet's
//                        CellInverted), its form (SQ_CELL_*) in bit 31 of y (bit 0), z and w
//   SQ_ARRAY_CELL_FACES  four entries per cell, in VTK's face order (tetrahedronCorner)
//   SQ_ARRAY_FACES       uvec2 per face: inner cell | SQ_TET_FACE_FOLDED, outer cell (-1 outside)
//   SQ_ARRAY_TRIANGLES, SQ_ARRAY_CONNECTIVITY  empty: triangle f is face f (FaceSet's identity),
//                        whose vertices are its inner cell's face, wound out of that cell
//                        (tetFaceTriangle); a cell's vertices are its record
// 32 bytes per cell and 8 per face instead of 64 and 48 (cell record, connectivity, cell faces;
// face and triangle records), and a walk's step reads the vertex ids and the cell-face entries
// at the cell's index instead of after its record. Encoded by DeviceMesh.cxx, decoded by
// Bindings.glsl and by the float path's accessors (Testing/Cxx/FloatPath.cxx), through these
// functions alone.
#ifndef SQ_TETRAHEDRAL_LAYOUT_H
#define SQ_TETRAHEDRAL_LAYOUT_H

#include "SqLanguage.h"

#define SQ_TET_HIGH_BIT 0x80000000u   // the bit of a vertex or cell id that carries a flag (ids are below 2^31)
#define SQ_TET_ID_BITS 0x7FFFFFFFu
#define SQ_TET_FACE_FOLDED 0x80000000u // in a face record's x: the face is folded (FaceSet::folded)

SQ_SHARED_BEGIN

// Vertex i of face `side` of VTK's tetrahedron (CellGeometry.cxx: (0, 1, 3), (1, 2, 3),
// (2, 0, 3), (0, 2, 1)), each face's vertices turning out of a cell of positive volume.
SQ_FUNCTION int tetrahedronCorner(int side, int i)
{
  if (side == 3)
    return i == 0 ? 0 : (i == 1 ? 2 : 1);
  return i == 2 ? 3 : (i == 0 ? side : (side + 1) % 3);
}

SQ_FUNCTION uint tetVertex(uvec4 record, int i)
{
  return record[i] & SQ_TET_ID_BITS;
}

SQ_FUNCTION int tetForm(uvec4 record)
{
  return int((record.y >> 31) | ((record.z >> 31) << 1) | ((record.w >> 31) << 2));
}

// The cell's record: its vertices, whether VTK's faces wind into it, its form (SQ_CELL_*, 0 to 7).
SQ_FUNCTION uvec4 tetRecord(uvec4 vertices, bool facesWindInward, int form)
{
  const uint f = uint(form);
  return uvec4(vertices.x | (facesWindInward ? SQ_TET_HIGH_BIT : 0u), vertices.y | ((f & 1u) << 31),
    vertices.z | (((f >> 1) & 1u) << 31), vertices.w | (((f >> 2) & 1u) << 31));
}

// The triangle of face `side` of the cell, in the winding FaceSet gives the faces whose inner
// cell it is (outwardVertices, fanStart: a triangle's own vertices from the first, reversed where
// VTK's faces wind into the cell).
SQ_FUNCTION uvec3 tetFaceTriangle(uvec4 record, int side)
{
  const uint a = tetVertex(record, tetrahedronCorner(side, 0));
  const uint b = tetVertex(record, tetrahedronCorner(side, 1));
  const uint c = tetVertex(record, tetrahedronCorner(side, 2));
  return (record.x & SQ_TET_HIGH_BIT) != 0u ? uvec3(c, b, a) : uvec3(a, b, c);
}

// Which of the cell's four cell-face entries (face id, or -id - 1) names `face`; 0 where none does.
SQ_FUNCTION int tetSideOfFace(ivec4 entries, uint face)
{
  int side = 0;
  for (int k = 1; k < 4; ++k)
  {
    const int code = entries[k];
    side = uint(code >= 0 ? code : -code - 1) == face ? k : side;
  }
  return side;
}

SQ_SHARED_END

#endif // SQ_TETRAHEDRAL_LAYOUT_H
