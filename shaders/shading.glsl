// Frame parameters shared by the raster shaders (std430, mirrored in render/gpu_types.h).
struct Light {
  vec4 position_type;   // xyz: direction TO the light (directional) or position (point); w: 0 dir, 1 point
  vec4 colour;          // rgb: colour * intensity (radiance scale); a: casts the shadow (1) or not
};
struct Material {
  vec4 base_colour;     // rgb linear albedo, a: roughness
  vec4 params;          // x: specular reflectance F0, y: wrap (0 none .. 1), z: kind (0 surface, 1 eye), w: subsurface amount
  vec4 subsurface;      // rgb tint of light scattered under the surface
  vec4 eye_centre;      // xyz (kind 1)
  vec4 eye_forward;     // xyz unit gaze, w: iris angular radius (radians)
  vec4 iris_colour;     // rgb
};
layout(std430, binding = 4) readonly buffer Frame {
  mat4 view_proj;
  mat4 view;
  mat4 light_view_proj;
  vec4 camera_position;  // xyz
  vec4 ambient;          // rgb ambient (sky) radiance
  uvec4 counts;          // x: light count
  Light lights[4];
  Material materials[8];
} frame;
