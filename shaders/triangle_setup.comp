#version 450
#extension GL_GOOGLE_include_directive : require
// One invocation per refined triangle, once its corners have moved. It reads the three
// corners once for everything the frame needs of the triangle:
// - its cross product, twice its area long, which normals.comp sums per vertex (area
//   weighting for free);
// - the shading pass's set-up (shade.glsl): the perspective-correct barycentrics as three
//   planes over the image's NDC, the unit plane normal and the object. A pixel then picks
//   among its triangles with three vec4 reads instead of their corners, their positions,
//   their object and three projections each (on lavapipe every read is a gather);
// - the screen tiles its projected box touches, padded by a pixel (a pixel's MSAA samples
//   lie inside it; rounding). Conservative: a marked tile may see nothing, which the
//   shading pass handles; an unmarked one is background for certain. A triangle reaching
//   behind the camera marks every tile; one of a hidden object (the visibility pass does
//   not draw it: the shipped head's hair by default) marks none, or the tiles only its
//   box reaches would be shaded for nothing (16 % of the shipped head's portrait tiles).
#include "tiles.glsl"
layout(local_size_x = 256) in;

layout(std430, binding = 0) writeonly buffer FaceNormals { vec4 face_normal[]; };
// Per triangle three vec4: xyz the plane of corner k's perspective-correct weight before
// normalisation, q_k = dot(xyz, (ndc, 1)) (its screen-space barycentric over its clip w);
// w: the unit plane normal octahedron-encoded (planes 0 and 1), the object (plane 2, as a
// float: exact). Every triangle has them, one with a corner behind the camera too, so the
// shading pass decodes every triangle alike (a second way for the few, a loop inside its
// loop over a pixel's triangles, cost lavapipe 4 ms a frame where no pixel took it).
layout(std430, binding = 1) writeonly buffer Setup { vec4 setup[]; };
layout(std430, binding = 2) writeonly buffer TileFlags { uint covered[]; };  // per tile, then "every tile"
// The positions (w: the lips' share), the triangles' corners and objects, as texels
// (vk::TexelView says why).
layout(binding = 3) uniform samplerBuffer pos;
layout(binding = 4) uniform usamplerBuffer tri;
layout(binding = 5) uniform usamplerBuffer triangle_object;

layout(push_constant) uniform Params {
  mat4 view_proj;
  uvec4 size;    // x width, y height, z tiles across, w triangles
  uvec4 hidden;  // x: bit i set when object i is hidden
} params;

void main() {
  const uint t = gl_GlobalInvocationID.x;
  if (t >= params.size.w) return;
  vec3 corner[3];
  vec4 clip[3];
  for (uint k = 0u; k < 3u; ++k) {
    corner[k] = texelFetch(pos, int(texelFetch(tri, int(3u * t + k)).r)).xyz;
    clip[k] = params.view_proj * vec4(corner[k], 1.0);
  }
  const vec3 normal = cross(corner[1] - corner[0], corner[2] - corner[0]);
  face_normal[t] = vec4(normal, 0.0);
  const float length_ = length(normal);
  const vec3 unit = length_ > 0.0 ? normal / length_ : vec3(0.0, 0.0, 1.0);
  // Octahedral encoding (Cigolle et al. 2014): the upper half folds onto the square as is,
  // the lower half onto its corners.
  vec2 oct = unit.xy / (abs(unit.x) + abs(unit.y) + abs(unit.z));
  if (unit.z < 0.0) oct = (1.0 - abs(oct.yx)) * vec2(oct.x >= 0.0 ? 1.0 : -1.0, oct.y >= 0.0 ? 1.0 : -1.0);
  const uint object = texelFetch(triangle_object, int(t)).r;
  const vec3 extra = vec3(oct, float(object));

  const bool behind = !(clip[0].w > 0.0) || !(clip[1].w > 0.0) || !(clip[2].w > 0.0);
  vec2 p[3];
  for (uint k = 0u; k < 3u; ++k) p[k] = clip[k].xy / max(clip[k].w, 1e-30);
  // Corner k's screen barycentric is the edge function of the opposite edge over the
  // area (the rasteriser's), a plane over NDC; over its clip w it interpolates linearly
  // in screen space, and the three normalised are the perspective-correct weights.
  const float area = (p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[1].y - p[0].y) * (p[2].x - p[0].x);
  // With a corner behind the camera the projected corners mean nothing, but the planes are
  // still the rows of the inverse of the corners' (x, y, w) as columns (homogeneous
  // rasterisation, Olano & Greer 1997): a point of the triangle's plane with weights b has
  // (x, y, w) = M b = w (ndc, 1), so q = M^-1 (ndc, 1) = b / w. Seen edge-on (no sample can
  // see it) the weights are a third each at the corners' mean depth.
  const vec3 c0 = clip[0].xyw, c1 = clip[1].xyw, c2 = clip[2].xyw;
  const float det = dot(c0, cross(c1, c2));
  const vec3 inverse_rows[3] = vec3[3](cross(c1, c2), cross(c2, c0), cross(c0, c1));
  const float mean_w = max(abs(clip[0].w + clip[1].w + clip[2].w) / 3.0, 1e-30);
  for (uint k = 0u; k < 3u; ++k) {
    const vec2 a = p[(k + 1u) % 3u], b = p[(k + 2u) % 3u];
    // edge(a, b, x) = (b.x - a.x)(x.y - a.y) - (b.y - a.y)(x.x - a.x), as a plane in x
    vec3 plane = vec3(-(b.y - a.y), b.x - a.x, (b.y - a.y) * a.x - (b.x - a.x) * a.y) / (area * clip[k].w);
    if (behind || area == 0.0) plane = det != 0.0 ? inverse_rows[k] / det : vec3(0.0, 0.0, 1.0 / (3.0 * mean_w));
    setup[3u * t + k] = vec4(plane, extra[k]);
  }

  if ((params.hidden.x & (1u << object)) != 0u) return;
  const uint tiles = params.size.z * ((params.size.y + kTileHeight - 1u) / kTileHeight);
  if (behind) {
    covered[tiles] = 1u;
    return;
  }
  vec2 lo = vec2(1e30), hi = vec2(-1e30);
  for (uint k = 0u; k < 3u; ++k) {
    const vec2 px = (p[k] * 0.5 + 0.5) * vec2(params.size.xy);
    lo = min(lo, px);
    hi = max(hi, px);
  }
  const vec2 last_pixel = vec2(params.size.xy) - 1.0;
  const vec2 first = max(floor(lo) - 1.0, vec2(0.0)), last = min(floor(hi) + 1.0, last_pixel);
  if (any(greaterThan(first, last))) return;  // off screen
  const uvec2 t0 = uvec2(first) / uvec2(kTileWidth, kTileHeight), t1 = uvec2(last) / uvec2(kTileWidth, kTileHeight);
  for (uint y = t0.y; y <= t1.y; ++y)
    for (uint x = t0.x; x <= t1.x; ++x) covered[y * params.size.z + x] = 1u;
}
