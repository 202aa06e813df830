#version 450
#extension GL_GOOGLE_include_directive : require
// The shading pass over a multisampled visibility target (shade.glsl).
#define MULTISAMPLED 1
#include "shade.glsl"
