#version 450
// The benchmark's floor: the same triangles with the cheapest possible fragment stage.
layout(location = 0) out vec4 out_colour;
void main() { out_colour = vec4(1.0); }
