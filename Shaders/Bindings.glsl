// Descriptor declarations, specialization constants and the accessors of the mesh's arrays,
// shared by every traversal shader (the face-crossing rule over them: crossing in SqCellExits.h).
#extension GL_EXT_buffer_reference : require
#extension GL_EXT_buffer_reference_uvec2 : require

#include "SqShared.h"
#include "SqCellShapes.h"
#include "SqTetrahedralLayout.h"

layout(constant_id = SQ_SPEC_METHOD) const int Method = 0;
layout(constant_id = SQ_SPEC_CELL_DATA) const int CellData = 0;
layout(constant_id = SQ_SPEC_DEPTH) const int HasDepth = 0;
layout(constant_id = SQ_SPEC_SHAPES) const int Shapes = 1;
layout(constant_id = SQ_SPEC_SAMPLING) const int Adaptive = 0;
layout(constant_id = SQ_SPEC_INTEGRATION) const int Exact = 0;
layout(constant_id = SQ_SPEC_SHADING) const int Shade = 0;
layout(constant_id = SQ_SPEC_CLIP_PLANES) const int ClipPlanes = 0;
layout(constant_id = SQ_SPEC_CHUNK_BITS) const int ChunkBits = 0;
layout(constant_id = SQ_SPEC_JITTER) const int Jitter = 0;
layout(constant_id = SQ_SPEC_TETRAHEDRAL_LAYOUT) const int TetrahedralLayout = 0;
layout(constant_id = SQ_SPEC_TILED_LAUNCH) const int TiledLaunch = 0;
layout(constant_id = SQ_SPEC_COMPONENT_MIX) const int ComponentMix = SQ_MIX_ONE;

#ifndef SQ_SPLIT_WALK // the split walk's compute shader traces no rays (Traversal.glsl)
layout(set = 0, binding = SQ_BINDING_TLAS) uniform accelerationStructureEXT faceStructure;
#endif
layout(std140, set = 0, binding = SQ_BINDING_FRAME) uniform Frame { FrameParams frame; };
layout(std430, set = 0, binding = SQ_BINDING_STEP_TABLE) readonly buffer StepTable { vec4 stepTable[]; };
layout(std430, set = 0, binding = SQ_BINDING_DEPTH) readonly buffer Depth { float depthNdc[]; };
layout(std430, set = 0, binding = SQ_BINDING_COLOR) writeonly buffer Color { vec4 color[]; };
layout(std430, set = 0, binding = SQ_BINDING_COUNTS) writeonly buffer Counts { PixelCounts pixelCounts[]; };
layout(std430, set = 0, binding = SQ_BINDING_MACROCELLS) readonly buffer Macrocells { uint macrocellStrides[]; };
layout(std430, set = 0, binding = SQ_BINDING_PREINTEGRATION) readonly buffer PreIntegration { float preIntegration[]; };
layout(std430, set = 0, binding = SQ_BINDING_TRANSFER_KNOTS) readonly buffer TransferKnots { TransferKnot transferKnots[]; };
layout(std430, set = 0, binding = SQ_BINDING_TRANSFER_INTERVALS) readonly buffer TransferIntervals { int transferIntervals[]; };
layout(std430, set = 0, binding = SQ_BINDING_SUSPENDED_RAYS) buffer SuspendedRays { SuspendedRay suspendedRays[]; };
layout(std430, set = 0, binding = SQ_BINDING_RAY_STATUS) buffer RayStatus { uint rayStatus[]; };
#ifdef SQ_PHASE_CLOCKS
#extension GL_ARB_shader_clock : require
layout(std430, set = 0, binding = SQ_BINDING_PHASE_CLOCKS) writeonly buffer PhaseClocks { uvec2 pixelClocks[]; };
#endif

// ---- the mesh's arrays (SQ_ARRAY_* of SqShared.h), one chunk each or split into chunks ----

layout(buffer_reference, std430, buffer_reference_align = 16) readonly buffer Vec4Chunk { vec4 at[]; };
layout(buffer_reference, std430, buffer_reference_align = 16) readonly buffer IVec4Chunk { ivec4 at[]; };
layout(buffer_reference, std430, buffer_reference_align = 16) readonly buffer UVec4Chunk { uvec4 at[]; };
layout(buffer_reference, std430, buffer_reference_align = 16) readonly buffer TriangleChunk { TriangleRecord at[]; };
layout(buffer_reference, std430, buffer_reference_align = 8) readonly buffer UVec2Chunk { uvec2 at[]; };
layout(buffer_reference, std430, buffer_reference_align = 4) readonly buffer IntChunk { int at[]; };
layout(buffer_reference, std430, buffer_reference_align = 4) readonly buffer FloatChunk { float at[]; };

// The address of the chunk of `array` that holds element `index` (of 2^elementBits bytes), and
// in `index` the element's place in that chunk. With ChunkBits 0 every array is one chunk, and
// this is a constant read of the frame's block.
uvec2 chunkOf(uint array, uint elementBits, inout uint index)
{
  uint chunk = 0u;
  if (ChunkBits != 0)
  {
    const uint shift = uint(ChunkBits) - elementBits;
    chunk = index >> shift;
    index &= (1u << shift) - 1u;
  }
  const uvec4 pair = frame.meshChunks[(array * SQ_MAX_CHUNKS + chunk) >> 1];
  return (chunk & 1u) == 0u ? pair.xy : pair.zw;
}

// The raw records of the general layout (SqShared.h): a triangle's unit normal and its face and
// vertex ids, a face's cells and triangles, a cell's first vertex, shape and form, first
// cell-face entry and count; of the tetrahedral layout (SqTetrahedralLayout.h): a face's cells, a
// cell's vertices and flags (cellRecord), a cell's four cell-face entries.
vec4 triangleNormalRecord(uint t)
{
  return TriangleChunk(chunkOf(SQ_ARRAY_TRIANGLES, 5u, t)).at[t].normal;
}

ivec4 triangleRecord(uint t)
{
  return TriangleChunk(chunkOf(SQ_ARRAY_TRIANGLES, 5u, t)).at[t].face;
}

ivec4 faceRecord(uint f)
{
  return IVec4Chunk(chunkOf(SQ_ARRAY_FACES, 4u, f)).at[f];
}

uvec4 cellRecord(uint cell)
{
  return UVec4Chunk(chunkOf(SQ_ARRAY_CELLS, 4u, cell)).at[cell];
}

uvec2 tetFaceRecord(uint f)
{
  return UVec2Chunk(chunkOf(SQ_ARRAY_FACES, 3u, f)).at[f];
}

ivec4 tetCellFaceEntries(uint cell)
{
  return IVec4Chunk(chunkOf(SQ_ARRAY_CELL_FACES, 4u, cell)).at[cell];
}

int connectivityAt(uint k)
{
  return IntChunk(chunkOf(SQ_ARRAY_CONNECTIVITY, 2u, k)).at[k];
}

// Entry k of the cell-face list: the face id, or -id - 1 where its normal points into the cell.
int cellFaceEntry(uint k)
{
  return IntChunk(chunkOf(SQ_ARRAY_CELL_FACES, 2u, k)).at[k];
}

// ---- the mesh as the traversal reads it (SqCellExits.h lists the accessors; the CPU's are
// Mapper/core/traversal/CpuScene.h's) ----

vec3 meshPoint(uint id)
{
  return Vec4Chunk(chunkOf(SQ_ARRAY_POINTS, 4u, id)).at[id].xyz;
}

uvec3 triangleVertices(uint t)
{
  if (TetrahedralLayout == 1) // triangle t is face t, its inner cell's face
  {
    const uint inner = tetFaceRecord(t).x & SQ_TET_ID_BITS;
    return tetFaceTriangle(cellRecord(inner), tetSideOfFace(tetCellFaceEntries(inner), t));
  }
  return uvec3(triangleRecord(t).yzw);
}

vec3 triangleNormal(uint t) // general layout: a unit vector; tetrahedral: from the points
{
  if (TetrahedralLayout == 1)
  {
    const uvec3 v = triangleVertices(t);
    const vec3 a = meshPoint(v.x);
    return cross(meshPoint(v.y) - a, meshPoint(v.z) - a);
  }
  return triangleNormalRecord(t).xyz;
}

uint triangleFace(uint t)
{
  return TetrahedralLayout == 1 ? t : uint(triangleRecord(t).x);
}

ivec2 faceCells(uint f)
{
  if (TetrahedralLayout == 1)
  {
    const uvec2 record = tetFaceRecord(f);
    return ivec2(int(record.x & SQ_TET_ID_BITS), max(int(record.y), -1));
  }
  return max(faceRecord(f).xy, ivec2(-1)); // SQ_OUTSIDE_HULL is outside
}

bool faceOnHull(uint f)
{
  return (TetrahedralLayout == 1 ? int(tetFaceRecord(f).y) : faceRecord(f).y) == SQ_OUTSIDE_HULL;
}

uvec2 faceTriangles(uint f)
{
  if (TetrahedralLayout == 1)
    return uvec2(f, f + 1u);
  const ivec4 record = faceRecord(f);
  return uvec2(record.z, record.z + (record.w & ~SQ_FACE_FOLDED));
}

bool faceFolded(uint f)
{
  if (TetrahedralLayout == 1)
    return (tetFaceRecord(f).x & SQ_TET_FACE_FOLDED) != 0u;
  return (faceRecord(f).w & SQ_FACE_FOLDED) != 0;
}

uvec2 cellFaceEntries(int cell)
{
  if (TetrahedralLayout == 1)
    return uvec2(4 * cell, 4 * cell + 4);
  const uvec4 record = cellRecord(cell);
  return uvec2(record.z, record.z + record.w);
}

uint cellFaceAt(uint k)
{
  const int code = cellFaceEntry(k);
  return uint(code >= 0 ? code : -code - 1);
}

float cellFaceOutward(uint k)
{
  return cellFaceEntry(k) >= 0 ? 1.0 : -1.0;
}

int cellForm(int cell)
{
  if (TetrahedralLayout == 1)
    return tetForm(cellRecord(cell));
  return int((cellRecord(cell).y >> 8) & 0x7u);
}

int cellShape(int cell)
{
  return Shapes == 1 ? SQ_SHAPE_TETRAHEDRON : int(cellRecord(cell).y & 0xFFu); // Shapes: one bit per shape present
}

int cellVertex(int cell, int i)
{
  if (TetrahedralLayout == 1)
    return int(tetVertex(cellRecord(cell), i));
  return connectivityAt(cellRecord(cell).x + uint(i));
}

// Multi-component scalars (ComponentMix not SQ_MIX_ONE): point or cell i's components.
vec4 componentsAt(uint i)
{
  return Vec4Chunk(chunkOf(SQ_ARRAY_SCALARS, 4u, i)).at[i];
}

// The scalar of point or cell i; of multi-component scalars the component whose gradient shades.
float scalarAt(uint i)
{
  if (ComponentMix != SQ_MIX_ONE)
    return componentsAt(i)[SQ_MIX_PRIMARY(ComponentMix)];
  return FloatChunk(chunkOf(SQ_ARRAY_SCALARS, 2u, i)).at[i];
}

// The triangle a query hit: the instance's bottom-level structure holds frame.structures.x
// triangles (all of them where there is one).
uint hitTriangle(uint instance, uint primitive)
{
  return instance * frame.structures.x + primitive;
}

