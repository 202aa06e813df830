#version 450
#extension GL_GOOGLE_include_directive : require
// The key light's shadow map (shadow.glsl).
#define SHADOW_MAP 0
#include "shadow.glsl"
