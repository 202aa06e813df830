#version 450
#extension GL_GOOGLE_include_directive : require
// The shading pass over a one-sample visibility target (shade.glsl).
#include "shade.glsl"
