#version 450
#extension GL_GOOGLE_include_directive : require
// Object-id pass, one sample per pixel: integer ids cannot be averaged by an MSAA
// resolve (and lavapipe offers no multisampled integer targets), so ids get their own
// cheap single-sample raster. 0 = background, object + 1 otherwise.
layout(std430, binding = 3) readonly buffer TriangleObject { uint triangle_object[]; };
#include "shading.glsl"
layout(location = 0) out uint out_object;

void main() { out_object = triangle_object[gl_PrimitiveID] + 1u; }
