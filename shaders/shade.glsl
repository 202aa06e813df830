// Shading pass, one invocation per pixel (compute): reads the triangles the visibility
// pass's samples saw, shades each distinct sheet of surface among them once at the pixel
// centre (with the perspective-correct interpolation an MSAA fragment stage uses: the ray
// through the centre meets the triangle's plane), weights it by its samples, and writes
// every requested AOV straight into the frame's interleaved float layout
// (render/aov_layout.h).
// The single-sample AOVs (Z, N, albedo, id, motion) take the surface under the pixel
// centre, like a one-sample raster; Cryptomatte gets every object's coverage.
// Included by shade.comp (multisampled visibility) and shade_single.comp (one sample).
// One workgroup per covered screen tile (tiles.glsl; the rest get fill_background.comp).
// 16 x 8: smaller tiles hug the head's outline closer, but each workgroup has a fixed
// start-up cost on lavapipe: at 720p 16 x 8 and 16 x 4 were 5 % faster than 32 x 8, and
// 8 x 8 slower (docs/benchmarks.md).
// SHADE_OTHERS (shade_others.comp) builds the second pass: the pixels the first listed
// because they see more than one sheet (an object's edge, a fold), each adding the other
// sheets' shading to its beauty. lavapipe runs a loop for all pixels of a SIMD vector as
// often as its busiest pixel needs, so shading them in the first pass cost every pixel
// near an edge a second shading; listed, they fill vectors of their own. The eyes are
// shaded there too, all their sheets: lavapipe pays for code no pixel of a vector enters,
// and the eyes' (their procedural iris, their texture) cost the first pass 2 ms of the Face
// Cap head's 27 for the few pixels that see an eye.
#include "tiles.glsl"
#ifdef SHADE_OTHERS
layout(local_size_x = 64) in;
#else
layout(local_size_x = 128) in;  // a 16 x 8 tile (tiles.glsl's tile_local)
#endif

// Storage buffers: the frame's pixels, the tile lists and the other sheets in 0-2, the
// triangles' objects in 3 (Cryptomatte's), the frame parameters in 4 (shading.glsl's, where
// the raster passes have them too), the previous frame's positions in 5 (motion).
#ifdef SHADE_OTHERS
layout(std430, binding = 0) buffer Pixels { float pixels[]; };
#else
layout(std430, binding = 0) writeonly buffer Pixels { float pixels[]; };
#endif
layout(std430, binding = 1) readonly buffer TileLists { uint tile_lists[]; };
// The pixels with other sheets: a VkDispatchIndirectCommand for shade_others.comp (groups
// of 64), their count, then per pixel its index (y * width + x) and what the first pass
// left of it: bits 0-7, which of its distinct triangles (bit k: the k-th; the second pass
// does not decide again, so a sheet on the edge of the same_sheet tolerances is shaded
// exactly once); when the AOVs' surface is an eye, bits 8-11 the samples of its sheet,
// 12-14 its triangle's k, and bit 15 set when its albedo is the pixel's albedo AOV. Their
// order varies from run to run; what each pixel gets does not depend on it.
layout(std430, binding = 2) buffer OtherSheets { uint other_sheets[]; };
const uint kOtherGroups = 0u, kOtherCount = 3u, kFirstOther = 4u;
const uint kLeftTriangles = 0xFFu, kEyeHitsShift = 8u, kEyeTriangleShift = 12u, kEyeAlbedoBit = 1u << 15;
layout(std430, binding = 3) readonly buffer TriangleObject { uint triangle_object[]; };
#include "shading.glsl"
layout(std430, binding = 5) readonly buffer PreviousPositions { vec4 previous_pos[]; };
layout(binding = 6) uniform sampler2DShadow shadow_map;
#ifdef MULTISAMPLED
layout(binding = 7) uniform sampler2DMS visibility;
#else
layout(binding = 7) uniform sampler2D visibility;
#endif
// Every textured object's base colour, one layer each (render/textures.h), sRGB decoded by the sampler.
layout(binding = 8) uniform sampler2DArray base_colour_textures;
layout(binding = 9) uniform sampler2DShadow second_shadow_map;  // a second casting light's (lighting.glsl)
// What every pixel reads of its triangles, as texels (vk::TexelView says why): the set-up
// (triangle_setup.comp's), the refined positions (w: the lips' share) and normals, the
// triangles' corners, and per triangle corner (3 per triangle) the UVs, seams kept
// (head::HeadGeometry::corner_uvs).
layout(binding = 10) uniform samplerBuffer setup_texels;
layout(binding = 11) uniform samplerBuffer position_texels;
layout(binding = 12) uniform samplerBuffer normal_texels;
layout(binding = 13) uniform usamplerBuffer corner_texels;
layout(binding = 14) uniform samplerBuffer corner_uv_texels;
// Per triangle the cross product of its edges (triangle_setup.comp's face normals): its
// length, twice the area, gives the texture's level of detail one read instead of three.
layout(binding = 15) uniform samplerBuffer face_normal_texels;
uvec3 corners_of(uint triangle) {
  const int first = int(3u * triangle);
  return uvec3(texelFetch(corner_texels, first).r, texelFetch(corner_texels, first + 1).r,
               texelFetch(corner_texels, first + 2).r);
}
vec4 position_of(uint vertex) { return texelFetch(position_texels, int(vertex)); }
vec3 normal_of(uint vertex) { return texelFetch(normal_texels, int(vertex)).xyz; }
vec2 corner_uv(uint corner) { return texelFetch(corner_uv_texels, int(corner)).xy; }

// What of the code below a frame runs (render/head_renderer.cpp's ShadingFeatures): lavapipe
// pays for code that no pixel enters, so the renderer builds the pass for the parts its
// frames have. Textured eyes; the environment's SH (else the hemispheric sky); the key's
// penumbra (else one hard lookup); how many shadow maps are cast (0-2, the key's first);
// textured surfaces other than eyes.
layout(constant_id = 9) const bool kEyeTextures = true;
layout(constant_id = 10) const bool kEnvironment = true;
layout(constant_id = 11) const bool kSoftKey = true;
layout(constant_id = 12) const int kShadowMaps = 2;
layout(constant_id = 13) const bool kSurfaceTextures = true;
#include "lighting.glsl"

layout(push_constant) uniform Params {
  vec4 background;  // what an uncovered sample holds (alpha 0 when transparent)
  uvec4 size;       // x width, y height, z tiles across
} params;

// Fixed for the renderer's life, so the driver folds away what a render does not ask for:
// the samples per pixel, the floats per pixel and the first float of each AOV in the
// frame's layout (render/aov_layout.h; -1 absent). Cryptomatte is 2 layers x 3 x rgba.
layout(constant_id = 0) const uint kSamples = 4u;
layout(constant_id = 1) const uint kFloatsPerPixel = 4u;
layout(constant_id = 2) const int kBeauty = 0;
layout(constant_id = 3) const int kDepth = -1;
layout(constant_id = 4) const int kNormal = -1;
layout(constant_id = 5) const int kAlbedo = -1;
layout(constant_id = 6) const int kId = -1;
layout(constant_id = 7) const int kCryptomatte = -1;
layout(constant_id = 8) const int kMotion = -1;

// Whether this pass shades eyes: the second does; the first only when there is no second
// (one sample a pixel) or it shades nothing (no beauty: the albedo AOV from the surface).
#ifdef SHADE_OTHERS
const bool kEyesHere = true;
#else
const bool kEyesHere = kBeauty < 0 || kSamples == 1u;
#endif

const uint kMaxSamples = 8u;
const uint kRanks = 6u;  // Cryptomatte ranks per layer (the specification's default)

// What a pixel centre sees of one triangle. Barycentrics are the rasteriser's (in screen
// space from the projected vertices, then corrected for perspective: triangle_setup.comp
// writes them as planes over NDC), so the surface shaded here is the one an MSAA fragment
// stage would shade; they may fall outside the triangle (an edge pixel whose centre is off
// it: MSAA extrapolates too).
// On lavapipe each read of a buffer is a gather: hit_at reads the set-up that picking and
// merging need, on_surface the corners and positions, with_normal the normals, each only
// for the surfaces that need them.
struct Surface {
  uint triangle;
  uvec3 corners;  // vertex indices (on_surface)
  vec3 weights;   // perspective-correct barycentrics
  float depth;    // view depth (clip w) at the centre, to pick the nearest
  bool inside;    // the centre itself lies on the triangle
  vec4 p;         // position, and the lips' share in w (on_surface)
  vec3 facing;    // the triangle's plane's unit normal, turned towards the viewer
  vec3 n;         // unit shading normal, turned towards the viewer (with_normal)
  uint object;
};

// triangle_setup.comp's encoding of the plane normal.
vec3 unit_from_octahedron(vec2 e) {
  vec3 n = vec3(e, 1.0 - abs(e.x) - abs(e.y));
  float fold = max(-n.z, 0.0);
  n.xy += vec2(n.x >= 0.0 ? -fold : fold, n.y >= 0.0 ? -fold : fold);
  return normalize(n);
}

Surface hit_at(uint triangle, vec2 ndc, vec3 dir) {
  Surface s;
  s.triangle = triangle;
  const int first = int(3u * triangle);
  vec4 s0 = texelFetch(setup_texels, first), s1 = texelFetch(setup_texels, first + 1),
       s2 = texelFetch(setup_texels, first + 2);
  vec3 x = vec3(ndc, 1.0);
  vec3 q = vec3(dot(s0.xyz, x), dot(s1.xyz, x), dot(s2.xyz, x));
  float sum = q.x + q.y + q.z;
  s.weights = q / sum;
  s.depth = 1.0 / sum;
  s.inside = all(greaterThanEqual(q, vec3(0.0)));
  s.facing = unit_from_octahedron(vec2(s0.w, s1.w));
  if (dot(s.facing, dir) > 0.0) s.facing = -s.facing;
  s.object = uint(s2.w);
  return s;
}

// The corners and the point the centre sees, for a surface that is shaded or gives the AOVs.
Surface on_surface(Surface s) {
  s.corners = corners_of(s.triangle);
  s.p = s.weights.x * position_of(s.corners.x) + s.weights.y * position_of(s.corners.y) +
        s.weights.z * position_of(s.corners.z);
  return s;
}

Surface with_normal(Surface s, vec3 origin) {
  vec3 w = s.weights;
  s.n = normalize(w.x * normal_of(s.corners.x) + w.y * normal_of(s.corners.y) + w.z * normal_of(s.corners.z));
  if (dot(s.n, origin - s.p.xyz) < 0.0) s.n = -s.n;  // inside of the mouth and lips seen from behind
  return s;
}

Surface surface_at(uint triangle, vec2 ndc, vec3 origin, vec3 dir) {
  return with_normal(on_surface(hit_at(triangle, ndc, dir)), origin);
}

// Another triangle's surface under the same pixel centre (its depth, plane and object)
// lies on the sheet of `s`: the same object, depths within 0.2 % (0.5 mm at 0.25 m; a fold
// in front of a surface is further) and planes within 18 degrees (neighbours on a smooth
// surface; the lips' crease, an eyelid's edge are not one sheet).
bool same_sheet(Surface s, float depth, vec3 facing, uint object) {
  return s.object == object && abs(s.depth - depth) <= 0.002 * s.depth && dot(s.facing, facing) >= 0.95;
}

// An eye with a texture: its iris centred on the image, the iris's edge a quarter of the
// width from the centre (render/textures.h, centred_iris), read by the angle from the gaze
// axis and the azimuth around it, as the procedural eye is; the image fades into the
// procedural sclera over its outer fifth. The mip level: the image's texels per radian of
// the eye's surface times the radians one pixel covers there (its angle x distance / the
// eye's radius / the slant).
vec3 eye_texel(Surface s, Material m, vec3 origin, vec3 procedural) {
  const float edge_share = 0.25;
  EyePoint e = eye_point(m, s.p.xyz);
  float radius = max(length(s.p.xyz - m.eye_centre.xyz), 1e-6);
  float r = edge_share * e.angle / m.eye_forward.w;  // from the image's centre, in widths
  // The image as the viewer facing the eye sees it: its right is the eye's -x; rows run down.
  vec2 dir = length(e.across) > 1e-6 ? normalize(e.across) : vec2(-1.0, 0.0);
  vec2 uv = vec2(0.5) + min(r, 0.5) * vec2(-dir.x, -dir.y);
  vec2 size = vec2(textureSize(base_colour_textures, 0).xy);
  float texels_per_radian = edge_share * size.x / m.eye_forward.w;
  vec3 to_eye = origin - s.p.xyz;
  float slant = max(abs(dot(s.facing, normalize(to_eye))), 0.2);
  float lod = log2(max(texels_per_radian * frame.pixel.x * length(to_eye) / (radius * slant), 1e-6));
  vec3 image = textureLod(base_colour_textures, vec3(uv, float(m.crypto.z - 1u)), lod).rgb;
  return mix(image, procedural, smoothstep(0.4, 0.5, r));
}

// The albedo of a surface: its material's (surface_albedo), times its base-colour texture
// where it has one (not on the procedural eyes). The mip level matches the pixel's footprint
// (a compute pass has no derivatives): the world size one pixel covers at the surface (its
// angle x the distance / the slant, the slant floored at 0.2 so grazing views blur rather
// than alias) times the triangle's texels per world unit (its UV area in texels over its
// area).
vec3 albedo_of(Surface s, Material m, vec3 origin) {
  vec3 albedo = surface_albedo(m, s.p.w);
  // An if, not a once_if loop: most vectors have a textured pixel, and the loop costs them
  // more than the few without pay for running it masked.
  if (kSurfaceTextures && m.crypto.z > 0u && m.params.z < 0.5) {
    uint t = 3u * s.triangle;
    vec2 a = corner_uv(t), b = corner_uv(t + 1u), c = corner_uv(t + 2u);
    vec2 uv = s.weights.x * a + s.weights.y * b + s.weights.z * c;
    float area = length(texelFetch(face_normal_texels, int(s.triangle)).xyz);
    vec2 size = vec2(textureSize(base_colour_textures, 0).xy);
    vec2 e1 = (b - a) * size, e2 = (c - a) * size;
    float texels_per_unit = sqrt(abs(e1.x * e2.y - e1.y * e2.x) / max(area, 1e-12));
    vec3 to_eye = origin - s.p.xyz;
    float slant = max(abs(dot(s.facing, normalize(to_eye))), 0.2);
    float lod = log2(max(texels_per_unit * frame.pixel.x * length(to_eye) / slant, 1e-6));
    // v runs up the image (glTF, OBJ), the texture's rows down.
    albedo *= textureLod(base_colour_textures, vec3(uv.x, 1.0 - uv.y, float(m.crypto.z - 1u)), lod).rgb;
  }
  // An eye (in the passes that shade eyes: kEyesHere): procedural, or its texture faded
  // into the procedural sclera.
  for (uint i = 0u; i < once_if(kEyesHere && m.params.z > 0.5); ++i) {
    albedo = eye_albedo(m, s.p.xyz);
    if (kEyeTextures && m.crypto.z > 0u) albedo = eye_texel(s, m, origin, albedo);
  }
  return albedo;
}

// The beauty of one surface under the pixel centre (rgb, and alpha 1), and its albedo.
vec4 shaded(Surface s, vec3 origin, out vec3 albedo) {
  Material m = frame.materials[s.object];
  vec3 v = normalize(origin - s.p.xyz);
  albedo = albedo_of(s, m, origin);
  return vec4(lit_colour(m, s.p.xyz, s.n, v, albedo), 1.0);
}

vec3 previous_position(Surface s) {
  return s.weights.x * previous_pos[s.corners.x].xyz + s.weights.y * previous_pos[s.corners.y].xyz +
         s.weights.z * previous_pos[s.corners.z].xyz;
}

vec2 to_pixel(vec3 p) {
  vec4 c = frame.view_proj * vec4(p, 1.0);
  return (c.xy / c.w * 0.5 + 0.5) * vec2(params.size.xy);
}

uint sample_triangle(ivec2 px, int s) {
#ifdef MULTISAMPLED
  return uint(texelFetch(visibility, px, s).r);
#else
  return uint(texelFetch(visibility, px, 0).r);
#endif
}

void put(uint base, int offset, uint k, float value) {
  if (offset >= 0) pixels[base + uint(offset) + k] = value;
}

// Adds `coverage` of `hash` to one layer's list, merging equal hashes.
void add_coverage(inout uint hashes[kMaxSamples], inout float cover[kMaxSamples], inout uint n, uint hash,
                  float coverage) {
  for (uint i = 0u; i < n; ++i)
    if (hashes[i] == hash) {
      cover[i] += coverage;
      return;
    }
  hashes[n] = hash;
  cover[n] = coverage;
  ++n;
}

// Writes one layer's ranks, largest coverage first (ties keep sample order: deterministic).
void put_layer(uint base, int offset, uint hashes[kMaxSamples], float cover[kMaxSamples], uint n) {
  for (uint r = 0u; r < kRanks; ++r) {
    uint best = n;
    for (uint i = 0u; i < n; ++i)
      if (cover[i] >= 0.0 && (best == n || cover[i] > cover[best])) best = i;
    float id = 0.0, coverage = 0.0;
    if (best < n) {
      id = uintBitsToFloat(hashes[best]);
      coverage = cover[best];
      cover[best] = -1.0;
    }
    put(base, offset, 2u * r, id);
    put(base, offset, 2u * r + 1u, coverage);
  }
}

void main() {
#ifdef SHADE_OTHERS
  if (gl_GlobalInvocationID.x >= other_sheets[kOtherCount]) return;
  const uint listed = other_sheets[kFirstOther + 2u * gl_GlobalInvocationID.x];
  const uint left = other_sheets[kFirstOther + 2u * gl_GlobalInvocationID.x + 1u];
  const uint eye_hits = (left >> kEyeHitsShift) & 0xFu, eye_k = (left >> kEyeTriangleShift) & 0x7u;
  const uvec2 px = uvec2(listed % params.size.x, listed / params.size.x);
#else
  const uvec2 px = tile_pixel(tile_lists[kFirstListed + gl_WorkGroupID.x], params.size.z, tile_local(gl_LocalInvocationIndex));
  if (px.x >= params.size.x || px.y >= params.size.y) return;
#endif
  const uint samples = kSamples;
  const uint base = (px.y * params.size.x + px.x) * kFloatsPerPixel;

  uint triangles[kSamples], hits[kSamples];
  // Each sample's triangle + 1 (0: nothing); the distinct ones in sample order, with how
  // many samples saw each. Compared pairwise by sample index, which the compiler knows,
  // rather than searched: lavapipe turns an index only known per pixel into selects over
  // the whole array.
  uint id[kSamples];
  for (uint s = 0u; s < samples; ++s) id[s] = sample_triangle(ivec2(px), int(s));
  uint distinct = 0u, empty = 0u;
  for (uint s = 0u; s < samples; ++s) {
    bool first = id[s] != 0u;
    uint seen = 0u;
    for (uint r = 0u; r < samples; ++r) {
      if (r < s && id[r] == id[s]) first = false;
      if (id[r] == id[s]) ++seen;
    }
    if (id[s] == 0u) ++empty;
    if (first) {
      triangles[distinct] = id[s] - 1u;
      hits[distinct] = seen;
      ++distinct;
    }
  }

  vec2 ndc = (vec2(px) + 0.5) / vec2(params.size.xy) * 2.0 - 1.0;
  vec4 far_point = frame.inverse_view_proj * vec4(ndc, 1.0, 1.0);
  vec3 origin = frame.camera_position.xyz;
  vec3 dir = normalize(far_point.xyz / far_point.w - origin);

#ifdef SHADE_OTHERS
  // The sheets the first pass left (it chose the AOVs' surface and the sheets): added to
  // the beauty it wrote.
  // Over the left sheets' bits, lowest first (the order of k): lavapipe runs a loop as often
  // as the busiest pixel of a SIMD vector needs, so looping over every distinct triangle
  // shaded each vector once per triangle (3-4 times) to add the one or two sheets left.
  // An eye's sheet that holds the AOVs' surface: its triangle's bit is among them, shaded
  // for all the sheet's samples, and its albedo is the albedo AOV when bit 15 says so.
  vec4 others_beauty = vec4(0.0);
  for (uint bits = left & kLeftTriangles; bits != 0u; bits &= bits - 1u) {
    const uint k = uint(findLSB(bits));
    vec3 albedo;
    const bool eye_sheet = eye_hits > 0u && k == eye_k;
    others_beauty += float(eye_sheet ? eye_hits : hits[k]) * shaded(surface_at(triangles[k], ndc, origin, dir), origin, albedo);
    if (kAlbedo >= 0 && eye_sheet && (left & kEyeAlbedoBit) != 0u)
      for (uint c = 0u; c < 3u; ++c) pixels[base + uint(kAlbedo) + c] = albedo[c];
  }
  for (uint c = 0u; c < 4u; ++c) pixels[base + uint(kBeauty) + c] += others_beauty[c] / float(samples);
#else
  // The one-sample AOVs take the nearest surface under the centre. With triangles smaller
  // than a pixel it may be one no sample saw: then the seen triangle the centre is least
  // outside of (the same smooth surface, extrapolated a little), unless most samples saw
  // nothing (the centre is off a silhouette).
  // Beauty: each distinct sheet of surface shaded once at the centre, weighted by the
  // samples it covers. Triangles on the sheet of the AOVs' surface (neighbours on one
  // smooth surface, whose shading at the centre agrees, and that surface is the one the
  // centre lies on, not an extrapolation) add their samples to its shading; the rest (an
  // edge of another object, a fold in front of a surface) are shaded on their own after.
  vec4 beauty = float(empty) * params.background;
  bool have_aov = false;
  float least_outside = -1e30;
  Surface aov = Surface(0u, uvec3(0u), vec3(0.0), 0.0, false, vec4(0.0), vec3(0.0), vec3(0.0), 0u);
  uint aov_k = 0u;
  float depth_of[kSamples];
  vec3 facing_of[kSamples];
  uint object_of[kSamples];
  // Bounded by the sample count, which the compiler knows, and left when no pixel of the
  // vector has more: 1.3 ms faster on lavapipe than `k < distinct` (a count only known per
  // pixel) for the loop the most pixels run longest. The other loops over triangles gained
  // nothing from it.
  for (uint k = 0u; k < samples; ++k) {
    if (k >= distinct) break;
    Surface s = hit_at(triangles[k], ndc, dir);
    depth_of[k] = s.depth;
    facing_of[k] = s.facing;
    object_of[k] = s.object;
    float inside = min(s.weights.x, min(s.weights.y, s.weights.z));
    if (!have_aov || (s.inside ? (!aov.inside || s.depth < aov.depth) : (!aov.inside && inside > least_outside))) {
      aov = s;
      aov_k = k;
      have_aov = true;
      least_outside = inside;
    }
  }
  if (have_aov) aov = with_normal(on_surface(aov), origin);
  // The AOVs take that surface unless the centre is off it and most samples saw nothing (a
  // pixel mostly off a silhouette); the beauty shades it either way.
  const bool keeps_aovs = have_aov && (aov.inside || 2u * empty < samples);
  vec3 aov_albedo = vec3(0.0);  // the AOVs' surface's, from its shading
  if (kBeauty >= 0) {
    uint aov_hits = 0u, left = 0u;
    for (uint k = 0u; k < distinct; ++k) {
      if (k == aov_k || same_sheet(aov, depth_of[k], facing_of[k], object_of[k]))
        aov_hits += hits[k];
      else
        left |= 1u << k;
    }
    // An eye's sheet goes to the second pass whole (SHADE_OTHERS says why), with its
    // samples and whether its albedo is the AOV's.
    const bool eye = !kEyesHere && have_aov && frame.materials[aov.object].params.z > 0.5;
    if (eye) {
      left |= 1u << aov_k | aov_hits << kEyeHitsShift | aov_k << kEyeTriangleShift;
      if (keeps_aovs) left |= kEyeAlbedoBit;
    }
    if (distinct > 0u && !eye) beauty += float(aov_hits) * shaded(aov, origin, aov_albedo);
    if (left != 0u) {
      const uint n = atomicAdd(other_sheets[kOtherCount], 1u);
      if (n % 64u == 0u) atomicAdd(other_sheets[kOtherGroups], 1u);
      other_sheets[kFirstOther + 2u * n] = px.y * params.size.x + px.x;
      other_sheets[kFirstOther + 2u * n + 1u] = left;
    }
  }
  beauty /= float(samples);
  for (uint c = 0u; c < 4u; ++c) put(base, kBeauty, c, beauty[c]);

  vec3 normal = vec3(0.0), albedo = vec3(0.0), motion = vec3(0.0);
  float depth = 0.0, object_id = 0.0;
  if (keeps_aovs) {
    normal = aov.n;
    if (kAlbedo >= 0) albedo = kBeauty >= 0 ? aov_albedo : albedo_of(aov, frame.materials[aov.object], origin);
    depth = -(frame.view * vec4(aov.p.xyz, 1.0)).z;
    object_id = float(aov.object + 1u);
    if (kMotion >= 0) {
      // Screen motion since the previous frame, in pixels, x right and y up (Nuke, Blender).
      vec2 now = to_pixel(aov.p.xyz), before = to_pixel(previous_position(aov));
      motion.xy = vec2(now.x - before.x, before.y - now.y);
    }
  }
  put(base, kDepth, 0u, depth);
  for (uint c = 0u; c < 3u; ++c) put(base, kNormal, c, normal[c]);
  for (uint c = 0u; c < 3u; ++c) put(base, kAlbedo, c, albedo[c]);
  put(base, kId, 0u, object_id);
  for (uint c = 0u; c < 2u; ++c) put(base, kMotion, c, motion[c]);

  // Cryptomatte: every object's (and material's) share of the samples, ranked.
  if (kCryptomatte >= 0) {
    uint object_hash[kMaxSamples], material_hash[kMaxSamples];
    float object_cover[kMaxSamples], material_cover[kMaxSamples];
    uint objects = 0u, materials = 0u;
    for (uint k = 0u; k < distinct; ++k) {
      uvec4 crypto = frame.materials[triangle_object[triangles[k]]].crypto;
      float coverage = float(hits[k]) / float(samples);
      add_coverage(object_hash, object_cover, objects, crypto.x, coverage);
      add_coverage(material_hash, material_cover, materials, crypto.y, coverage);
    }
    put_layer(base, kCryptomatte, object_hash, object_cover, objects);
    put_layer(base, kCryptomatte + int(2u * kRanks), material_hash, material_cover, materials);
  }
#endif
}
