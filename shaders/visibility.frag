#version 450
// Visibility pass: each sample keeps the triangle it sees, as a float (exact below 2^24,
// which HeadRenderer checks): lavapipe offers no multisampled integer targets. 0 = nothing.
// A draw covers a range of the triangles; the push constant is its first.
layout(push_constant) uniform Draw { uint first_triangle; } draw;
layout(location = 0) out float out_triangle;
void main() { out_triangle = float(draw.first_triangle + uint(gl_PrimitiveID) + 1u); }
