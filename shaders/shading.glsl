// Frame parameters shared by the raster and shading passes (mirrored by GpuFrame in
// render/head_renderer.cpp; every member a vec4 or made of them, so std140 lays it out as
// std430 would). A uniform buffer, not a storage buffer: lavapipe reads the latter one lane
// at a time even where every lane reads the same address (vk::buffer_descriptor_type).
struct Light {
  vec4 position_type;   // xyz: direction TO the light (directional) or position (point); w: 0 dir, 1 point
  vec4 colour;          // rgb: colour * intensity (radiance scale); a: the shadow map it casts into + 1 (0: none)
};
struct Material {
  vec4 base_colour;     // rgb linear albedo, a: roughness
  vec4 params;          // x: specular reflectance F0, y: wrap (0 none .. 1), z: kind (0 surface, 1 eye), w: subsurface amount
  vec4 subsurface;      // rgb tint of light scattered under the surface, a: cavity depth (0 none)
  vec4 eye_centre;      // xyz (kind 1)
  vec4 eye_forward;     // xyz unit gaze, w: iris angular radius (radians)
  vec4 iris_colour;     // rgb
  vec4 lip_colour;      // rgb: the lips' albedo where the surface's lip share is 1; a: 1 when set
  uvec4 crypto;         // x, y: Cryptomatte hashes (float bits) of the object's and its material's names;
                        // z: its base-colour texture's layer + 1 (0: untextured; shade.glsl); w: 1 when the
                        // texture's alpha cuts it out, 2 when it is hidden (cutout.glsl)
};
layout(std140, binding = 4) uniform Frame {
  mat4 view_proj;
  mat4 view;
  mat4 light_view_proj[2];  // world -> each shadow map's clip space (the key's first)
  mat4 inverse_view_proj;  // pixel -> world ray (the shading pass)
  vec4 camera_position;  // xyz
  vec4 ambient;          // rgb ambient (sky) radiance
  vec4 shadow;           // x: how far out along the normal the key's shadow map is looked up (world units);
                         // y: the key's penumbra in the map's uv; z: x for the second map
  vec4 pixel;            // x: the angle one pixel subtends at the image's centre (radians); yz: the image's
                         // size; w: the samples per pixel
  uvec4 counts;          // x: light count, y: 1 when an environment map lights the scene, z: how many
                         // lights cast shadows (0..2, a map each), w: always 1 (once_if)
  Light lights[4];
  Material materials[16];  // head::kMaxObjects
  vec4 sh[9];            // environment radiance in 9 SH coefficients (rgb)
} frame;

// How many times to run a piece of code that only some pixels need: 1 or 0, as a loop
// count. lavapipe (Mesa 22) runs both sides of every branch for all pixels of a SIMD
// vector, but skips a loop that no pixel of the vector enters, if the loop's count is not
// known when the shader is compiled: counts.w is 1, and only the renderer knows it.
//   for (uint i = 0u; i < once_if(needed); ++i) ...
uint once_if(bool needed) { return needed ? frame.counts.w : 0u; }

// Irradiance from the environment's SH (Ramamoorthi & Hanrahan), cosine-convolved.
vec3 sh_irradiance(vec3 n) {
  const float a0 = 3.14159265, a1 = 2.0943951, a2 = 0.78539816;
  return a0 * 0.282095 * frame.sh[0].rgb
       + a1 * 0.488603 * (n.y * frame.sh[1].rgb + n.z * frame.sh[2].rgb + n.x * frame.sh[3].rgb)
       + a2 * (1.092548 * (n.x * n.y * frame.sh[4].rgb + n.y * n.z * frame.sh[5].rgb + n.x * n.z * frame.sh[7].rgb)
               + 0.315392 * (3.0 * n.z * n.z - 1.0) * frame.sh[6].rgb
               + 0.546274 * (n.x * n.x - n.y * n.y) * frame.sh[8].rgb);
}

// Where a point of an eye lies, by the gaze: its angle from the gaze axis (radians), and its
// direction across the axis, x towards the eye's own left (the viewer's right is -x), y up.
struct EyePoint {
  float angle;
  vec2 across;
};
EyePoint eye_point(Material m, vec3 p) {
  vec3 d = normalize(p - m.eye_centre.xyz);
  vec3 f = normalize(m.eye_forward.xyz);
  vec3 side = normalize(cross(f, vec3(0.0, 1.0, 0.0)));
  vec3 up = cross(side, f);
  return EyePoint(acos(clamp(dot(d, f), -1.0, 1.0)), vec2(dot(d, side), dot(d, up)));
}

// Eye: sclera, iris with radial fibres and a limbal ring, pupil; by angle from the gaze axis.
vec3 eye_albedo(Material m, vec3 p) {
  EyePoint e = eye_point(m, p);
  float angle = e.angle;
  float iris = m.eye_forward.w;
  if (angle < iris * 0.42) return vec3(0.012);
  if (angle < iris) {
    float phi = atan(e.across.y, e.across.x);
    float fibres = 0.75 + 0.25 * sin(phi * 37.0) * sin(phi * 11.0 + angle * 40.0);
    float ring = smoothstep(iris * 0.8, iris, angle);
    return m.iris_colour.rgb * fibres * (1.0 - 0.7 * ring);
  }
  float vessels = 1.0 - 0.08 * smoothstep(iris * 2.5, iris * 4.0, angle);
  return vec3(0.82, 0.78, 0.74) * vessels;
}

// Inside the mouth, light reaches less the deeper a point lies behind the lips (the rig's
// frame: mouth at the origin, facing +z): exp(-depth / cavity depth), 1 outside.
float cavity_occlusion(Material m, vec3 p) {
  return m.subsurface.a > 0.0 ? exp(-max(-p.z, 0.0) / m.subsurface.a) : 1.0;
}

// `lips`: the surface's share of the lips' colour (the refined control points' w). Not an
// eye's (eye_albedo).
vec3 surface_albedo(Material m, float lips) {
  return m.lip_colour.a > 0.5 ? mix(m.base_colour.rgb, m.lip_colour.rgb, lips) : m.base_colour.rgb;
}
