#version 450
// Visibility pass: each sample keeps the triangle it sees, as a float (exact below 2^24,
// which HeadRenderer checks): lavapipe offers no multisampled integer targets. 0 = nothing.
layout(location = 0) out float out_triangle;
void main() { out_triangle = float(gl_PrimitiveID + 1); }
