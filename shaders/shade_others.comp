#version 450
#extension GL_GOOGLE_include_directive : require
// The second shading pass over a multisampled visibility target (shade.glsl): the pixels
// the first listed as seeing more than one sheet of surface add the others' shading.
#define MULTISAMPLED 1
#define SHADE_OTHERS 1
#include "shade.glsl"
