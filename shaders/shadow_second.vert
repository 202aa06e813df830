#version 450
#extension GL_GOOGLE_include_directive : require
// A second casting light's shadow map (shadow.glsl).
#define SHADOW_MAP 1
#include "shadow.glsl"
