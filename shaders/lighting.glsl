// Surface lighting, shared by the shading pass: energy-conserving Lambert + GGX (Smith,
// Schlick), a wrap / subsurface term for skin, PCF shadows from the key light, the
// environment's SH or a hemispheric sky. Needs shading.glsl and the `shadow_map` and
// `second_shadow_map` samplers (the key's, and a second casting light's).
const float PI = 3.14159265358979;

float ggx_d(float n_h, float a) {
  float a2 = a * a;
  float d = n_h * n_h * (a2 - 1.0) + 1.0;
  return a2 / (PI * d * d);
}
float smith_g1(float n_x, float a) {
  float k = a * 0.5;  // Schlick-GGX fit of Smith with alpha = roughness^2
  return n_x / (n_x * (1.0 - k) + k);
}
vec3 fresnel(float v_h, vec3 f0) {
  float x = 1.0 - v_h, x2 = x * x;  // Schlick's (1 - v.h)^5, by multiplication: pow is exp2(log2) in lavapipe
  return f0 + (1.0 - f0) * (x2 * x2 * x);
}

// A casting light's shadow at `p` from its map (`to_map`: world -> the map's clip space):
// 1 lit, 0 shadowed. Hard (`soft` false, a constant at every call, so the compiler keeps
// one of the two): one bilinear comparison. Soft: a light has a size, so its shadow edge is
// a penumbra (`half_width` is half its width in the map's uv, the key's frame.shadow.y
// wide): a 5x5 grid of bilinear depth comparisons across it, whose sum rises
// monotonically across a straight edge. Only where the four corner taps disagree (the SIMD
// vectors near an edge, on lavapipe) are the other 21 taken: in full light or full shadow
// four lookups decide. (Point-sampled corner depths instead, a fetch each where a
// comparison is a 2x2 gather, measured no faster: docs/benchmarks.md.)
float shadow_factor(sampler2DShadow shadow_map, mat4 to_map, vec3 p, float half_width, const bool soft) {
  vec4 l = to_map * vec4(p, 1.0);
  vec3 c = l.xyz / l.w;
  vec2 uv = c.xy * 0.5 + 0.5;
  if (any(lessThan(uv, vec2(0.0))) || any(greaterThan(uv, vec2(1.0))) || c.z > 1.0) return 1.0;
  if (!soft) return textureLod(shadow_map, vec3(uv, c.z), 0.0);
  // The loops have counts the compiler cannot know (shading.glsl's once_if), so lavapipe
  // neither unrolls them (the unrolled kernel cost every pixel 14 ms at 720p even where it
  // never ran) nor enters one that no pixel of a SIMD vector needs.
  float corners = 0.0;
  for (uint k = 0u; k < 4u * frame.counts.w; ++k)
    corners += textureLod(shadow_map, vec3(uv + half_width * vec2(float(k & 1u) * 2.0 - 1.0, float(k >> 1) * 2.0 - 1.0), c.z), 0.0);
  float lit = 0.25 * corners, sum = 0.0;
  uint taps = 25u * once_if(corners > 0.001 && corners < 3.999);
  for (uint k = 0u; k < taps; ++k)
    sum += textureLod(shadow_map, vec3(uv + 0.5 * half_width * vec2(float(k % 5u) - 2.0, float(k / 5u) - 2.0), c.z), 0.0);
  if (taps > 0u) lit = sum / 25.0;
  return lit;
}

// Linear, un-tone-mapped radiance leaving `p` towards the camera; `n` faces the viewer.
// Needs shade.glsl's feature constants (kEnvironment, kSoftKey, kShadowMaps).
vec3 lit_colour(Material m, vec3 p, vec3 n, vec3 v, vec3 albedo) {
  float roughness = max(m.base_colour.a, 0.03);
  float a = roughness * roughness;
  vec3 f0 = vec3(m.params.x);
  float wrap = m.params.y;

  vec3 colour = vec3(0.0);
  if (kEnvironment) {
    // Image-based: diffuse irradiance from the SH, and a rough stand-in for the
    // specular reflection (the irradiance seen along the mirror direction).
    float n_v0 = max(dot(n, v), 1e-4);
    vec3 F_env = fresnel(n_v0, f0) * (1.0 - roughness) * (1.0 - roughness);
    colour = (1.0 - F_env) * albedo * max(sh_irradiance(n), vec3(0.0)) / PI +
             F_env * max(sh_irradiance(reflect(-v, n)), vec3(0.0)) / PI;
  } else {
    colour = frame.ambient.rgb * albedo * (0.6 + 0.4 * n.y);  // hemispheric sky
  }
  // Each casting light's shadow, looked up once, before the loop over the lights. A second
  // casting light (a rim from behind) keeps its light off what the face hides from it: the
  // nose's side behind the cheek would otherwise catch its grazing Fresnel.
  float key_shadow = 1.0, second_shadow = 1.0;
  // The second's edges are hard (one bilinear lookup in a map of half the key's size, with
  // its own offset of two of its texels): a rim light's shadow lies where it grazes, and the
  // penumbra's taps would double the shadows' cost.
  // An eye looks its shadows up where it is, with no offset along the normal: it is a
  // closed sphere, and the shadow pass keeps the faces turned from the light, so the map
  // holds only its far side and it cannot shadow itself; the offset (two texels) would lift
  // a point under the upper lid above the lid's inner face, which lies within a fraction
  // of a millimetre of the eyeball, and the lid's shadow on the eye (a close-up's cue) would
  // be lost.
  const float along_normal = m.params.z > 0.5 ? 0.0 : 1.0;
  if (kShadowMaps >= 1)
    key_shadow = shadow_factor(shadow_map, frame.light_view_proj[0], p + n * (along_normal * frame.shadow.x),
                               0.5 * frame.shadow.y, kSoftKey);
  if (kShadowMaps >= 2)
    second_shadow = shadow_factor(second_shadow_map, frame.light_view_proj[1], p + n * (along_normal * frame.shadow.z),
                                  0.0, false);
  for (uint i = 0; i < frame.counts.x; ++i) {
    Light light = frame.lights[i];
    vec3 l;
    vec3 radiance = light.colour.rgb;
    if (light.position_type.w < 0.5) {
      l = normalize(light.position_type.xyz);
    } else {
      vec3 to_light = light.position_type.xyz - p;
      float dist2 = max(dot(to_light, to_light), 1e-6);
      l = to_light * inversesqrt(dist2);
      radiance /= dist2;  // inverse-square falloff
    }
    float shadow = light.colour.a > 1.5 ? second_shadow : light.colour.a > 0.5 ? key_shadow : 1.0;
    float n_l_raw = dot(n, l);
    float n_l = max(n_l_raw, 0.0);
    // Wrap lighting: light bleeds past the terminator, tinted like blood under skin.
    float wrapped = max((n_l_raw + wrap) / (1.0 + wrap), 0.0) / (1.0 + wrap);
    vec3 h = normalize(l + v);
    float n_v = max(dot(n, v), 1e-4), n_h = max(dot(n, h), 0.0), v_h = max(dot(v, h), 0.0);
    vec3 F = fresnel(v_h, f0);
    vec3 spec = ggx_d(n_h, a) * smith_g1(n_l, a) * smith_g1(n_v, a) * F / max(4.0 * n_v * n_l, 1e-4);
    vec3 kd = (1.0 - F);  // energy conservation: what the specular lobe reflects is not diffused
    vec3 diffuse = albedo / PI * mix(vec3(n_l * shadow), vec3(wrapped) * mix(vec3(1.0), m.subsurface.rgb, m.params.w) *
                                     mix(1.0, shadow, 0.7), m.params.w);
    // Intensities are scaled by PI so that intensity 1 lights a white diffuser to 1.
    colour += radiance * PI * (kd * diffuse + spec * n_l * shadow);
  }
  return colour * cavity_occlusion(m, p);
}
