// Descriptor declarations and specialization constants shared by every traversal shader.

#include "SqShared.h"

layout(constant_id = SQ_SPEC_METHOD) const int Method = 0;
layout(constant_id = SQ_SPEC_CELL_DATA) const int CellData = 0;
layout(constant_id = SQ_SPEC_DEPTH) const int HasDepth = 0;
layout(constant_id = SQ_SPEC_SHAPES) const int Shapes = 1;
layout(constant_id = SQ_SPEC_SAMPLING) const int Adaptive = 0;
layout(constant_id = SQ_SPEC_INTEGRATION) const int Exact = 0;
layout(constant_id = SQ_SPEC_SHADING) const int Shade = 0;
layout(constant_id = SQ_SPEC_CLIP_PLANES) const int ClipPlanes = 0;

layout(set = 0, binding = SQ_BINDING_TLAS) uniform accelerationStructureEXT faceStructure;
layout(std140, set = 0, binding = SQ_BINDING_FRAME) uniform Frame { FrameParams frame; };
layout(std430, set = 0, binding = SQ_BINDING_POINTS) readonly buffer Points { vec4 points[]; };
layout(std430, set = 0, binding = SQ_BINDING_TRIANGLES) readonly buffer Triangles { TriangleRecord triangles[]; };
layout(std430, set = 0, binding = SQ_BINDING_FACES) readonly buffer Faces { FaceRecord faces[]; };
layout(std430, set = 0, binding = SQ_BINDING_CELLS) readonly buffer Cells { uvec4 cells[]; };
layout(std430, set = 0, binding = SQ_BINDING_CONNECTIVITY) readonly buffer Connectivity { int connectivity[]; };
layout(std430, set = 0, binding = SQ_BINDING_CELL_FACES) readonly buffer CellFaces { int cellFaces[]; };
layout(std430, set = 0, binding = SQ_BINDING_SCALARS) readonly buffer Scalars { float scalars[]; };
layout(std430, set = 0, binding = SQ_BINDING_STEP_TABLE) readonly buffer StepTable { vec4 stepTable[]; };
layout(std430, set = 0, binding = SQ_BINDING_DEPTH) readonly buffer Depth { float depthNdc[]; };
layout(std430, set = 0, binding = SQ_BINDING_COLOR) writeonly buffer Color { vec4 color[]; };
layout(std430, set = 0, binding = SQ_BINDING_COUNTS) writeonly buffer Counts { PixelCounts pixelCounts[]; };
layout(std430, set = 0, binding = SQ_BINDING_MACROCELLS) readonly buffer Macrocells { uint macrocellStrides[]; };
layout(std430, set = 0, binding = SQ_BINDING_PREINTEGRATION) readonly buffer PreIntegration { float preIntegration[]; };
layout(std430, set = 0, binding = SQ_BINDING_TRANSFER_KNOTS) readonly buffer TransferKnots { TransferKnot transferKnots[]; };
layout(std430, set = 0, binding = SQ_BINDING_TRANSFER_INTERVALS) readonly buffer TransferIntervals { int transferIntervals[]; };

// How a ray of direction `d` crossing triangle `t` relates to the cells on its two sides
// (MeshGeometry::crossing).
ivec2 crossing(uint t, vec3 d)
{
  const ivec4 face = faces[triangles[t].face.x].cells;
  return dot(triangles[t].normal.xyz, d) > 0.0 ? ivec2(face.x, face.y) : ivec2(face.y, face.x);
}
