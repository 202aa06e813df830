#version 450
// Visibility pass: each sample keeps the triangle it sees, as a float (exact below 2^24,
// which HeadRenderer checks): lavapipe offers no multisampled integer targets. 0 = nothing.
// The triangle's number + 1 comes from its first corner (visibility.vert says why).
layout(location = 0) flat in uint triangle_plus_one;
layout(location = 0) out float out_triangle;
void main() { out_triangle = float(triangle_plus_one); }
