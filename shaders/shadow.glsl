// Shadow-map pass from a casting light: depth only. SHADOW_MAP (0 the key's, 1 a second
// light's) picks the light's matrix. Included by shadow.vert and shadow_second.vert.
layout(std430, binding = 0) readonly buffer Positions { vec4 pos[]; };
layout(std430, binding = 1) readonly buffer Normals { vec4 nrm[]; };
layout(std430, binding = 2) readonly buffer CornerUvs { vec2 corner_uv[]; };
layout(std430, binding = 3) readonly buffer TriangleObject { uint triangle_object[]; };
#include "shading.glsl"

void main() { gl_Position = frame.light_view_proj[SHADOW_MAP] * vec4(pos[gl_VertexIndex].xyz, 1.0); }
