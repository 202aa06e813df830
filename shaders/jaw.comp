#version 450
// Pass 2, jaw: rotate each control vertex about the jaw axis (through `pivot`, along
// `axis`) by angle * weight[v]; weight 1 moves rigidly (lower teeth, tongue), the skin
// fades from 1 on the chin to 0 above the lip corners.
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer In { vec4 morphed[]; };
layout(std430, binding = 1) readonly buffer Weights { float weight[]; };
layout(std430, binding = 2) writeonly buffer Out { vec4 deformed[]; };
layout(push_constant) uniform Params {
  vec4 pivot;       // xyz
  vec4 axis_angle;  // xyz = unit axis, w = angle in radians
  uint vertex_count;
} params;

vec3 rotate(vec3 v, vec3 k, float angle) {  // Rodrigues
  float c = cos(angle), s = sin(angle);
  return v * c + cross(k, v) * s + k * dot(k, v) * (1.0 - c);
}

void main() {
  uint v = gl_GlobalInvocationID.x;
  if (v >= params.vertex_count) return;
  vec3 p = morphed[v].xyz;
  float a = params.axis_angle.w * weight[v];
  if (a != 0.0) p = params.pivot.xyz + rotate(p - params.pivot.xyz, params.axis_angle.xyz, a);
  deformed[v] = vec4(p, morphed[v].w);
}
