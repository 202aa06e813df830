// Brows, lashes and hair are cards whose base-colour texture's alpha draws the strands.
// The visibility pass turns that alpha into coverage (cutout.frag, dithered alpha to
// coverage: with 4 samples a strand of alpha 0.3 keeps one sample's triangle at most pixels
// and two at some, the skin behind it the rest), so the shading pass blends strand and skin
// by it without sorting anything. Needs
// shading.glsl's Frame, the refined positions `pos`, the triangles' corners `triangles`,
// their UVs `corner_uv` (per corner: a UV seam, as the hair's parting, keeps both sides)
// and the texture array.
layout(binding = 6) uniform sampler2DArray cutout_textures;

// The UV under this fragment's pixel centre on triangle t: the camera ray through it meets
// the triangle's plane at barycentric (1 - u - v, u, v). Its gradients follow from the
// neighbouring pixels' (the derivatives of a value every invocation computes alike).
vec2 corner_uv_at_pixel(uint t) {
  vec3 a = pos[triangles[3u * t]].xyz, b = pos[triangles[3u * t + 1u]].xyz, c = pos[triangles[3u * t + 2u]].xyz;
  vec2 ndc = gl_FragCoord.xy / frame.pixel.yz * 2.0 - 1.0;
  vec4 far_point = frame.inverse_view_proj * vec4(ndc, 1.0, 1.0);
  vec3 origin = frame.camera_position.xyz, dir = far_point.xyz / far_point.w - origin;
  vec3 e1 = b - a, e2 = c - a, p = cross(dir, e2), s = origin - a, q = cross(s, e1);
  float inv = 1.0 / dot(e1, p);
  float u = dot(s, p) * inv, v = dot(dir, q) * inv;
  return (1.0 - u - v) * corner_uv[3u * t] + u * corner_uv[3u * t + 1u] + v * corner_uv[3u * t + 2u];
}

// The coverage of triangle t at this fragment: 1 for every object but a cut-out card (and
// 0 for a hidden object: the hair a scene did not ask for).
float coverage(uint t) {
  Material m = frame.materials[triangle_object[t]];
  float alpha = m.crypto.w == 2u ? 0.0 : 1.0;  // 2: hidden (scene/materials.h)
  for (uint i = 0u; i < once_if(m.crypto.w == 1u); ++i) {
    vec2 uv = corner_uv_at_pixel(t);
    vec2 du = dFdx(uv), dv = dFdy(uv);
    alpha = textureGrad(cutout_textures, vec3(uv.x, 1.0 - uv.y, float(m.crypto.z - 1u)), du, -dv).a;
  }
  return alpha;
}
