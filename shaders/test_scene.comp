#version 450
// The built-in test scene: a lit sphere on a ground plane, traced analytically per
// pixel. Output: linear RGBA + depth per pixel. Exercises compute, buffers and EXR
// output end to end before the mesh renderer exists.
layout(local_size_x = 8, local_size_y = 8) in;
layout(std430, binding = 0) writeonly buffer Pixels { vec4 rgba[]; };
layout(std430, binding = 1) writeonly buffer Depth { float z[]; };
layout(push_constant) uniform Params { uint width; uint height; float time; } params;

const float kNoHit = 1e30;

float hit_sphere(vec3 ro, vec3 rd, vec3 c, float r) {
  vec3 oc = ro - c;
  float b = dot(oc, rd);
  float h = b * b - (dot(oc, oc) - r * r);
  if (h < 0.0) return kNoHit;
  float t = -b - sqrt(h);
  return t > 0.0 ? t : kNoHit;
}

float hit_ground(vec3 ro, vec3 rd) {
  if (rd.y >= -1e-6) return kNoHit;
  return (-1.0 - ro.y) / rd.y;
}

void main() {
  uvec2 p = gl_GlobalInvocationID.xy;
  if (p.x >= params.width || p.y >= params.height) return;
  float aspect = float(params.width) / float(params.height);
  vec2 ndc = (vec2(p) + 0.5) / vec2(params.width, params.height) * 2.0 - 1.0;
  vec3 ro = vec3(0.0, 0.3, 4.0);
  vec3 rd = normalize(vec3(ndc.x * aspect * 0.45, -ndc.y * 0.45, -1.0));
  vec3 sphere = vec3(0.0, 0.0, 0.0);
  vec3 light_dir = normalize(vec3(-0.5, 0.8, 0.6));

  float ts = hit_sphere(ro, rd, sphere, 1.0);
  float tg = hit_ground(ro, rd);
  float t = min(ts, tg);
  vec3 colour = vec3(0.18, 0.20, 0.24);  // background
  float alpha = 0.0;
  if (t < kNoHit) {
    vec3 pos = ro + t * rd;
    vec3 n = ts < tg ? normalize(pos - sphere) : vec3(0.0, 1.0, 0.0);
    vec3 albedo = ts < tg ? vec3(0.80, 0.55, 0.45) : vec3(0.5);
    float shadow = hit_sphere(pos + n * 1e-3, light_dir, sphere, 1.0) < kNoHit ? 0.0 : 1.0;
    float diffuse = max(dot(n, light_dir), 0.0) * shadow;
    vec3 h = normalize(light_dir - rd);
    float spec = ts < tg ? pow(max(dot(n, h), 0.0), 64.0) * shadow : 0.0;
    colour = albedo * (0.15 + 0.85 * diffuse) + vec3(0.25 * spec);
    alpha = 1.0;
  }
  uint i = p.y * params.width + p.x;
  rgba[i] = vec4(colour, alpha);
  z[i] = t < kNoHit ? t : 0.0;
}
