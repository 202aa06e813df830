#version 450
#extension GL_GOOGLE_include_directive : require
// The visibility pass's draw of the cut-out cards (brows, lashes, hair): a sample keeps the
// card's triangle where the texture's alpha says it covers (cutout.glsl), in its own draw so
// the opaque triangles keep the plain fragment stage (visibility.frag) and its early depth test.
layout(std430, binding = 0) readonly buffer Positions { vec4 pos[]; };
layout(std430, binding = 2) readonly buffer CornerUvs { vec2 corner_uv[]; };
layout(std430, binding = 3) readonly buffer TriangleObject { uint triangle_object[]; };
layout(std430, binding = 5) readonly buffer Triangles { uint triangles[]; };
#include "shading.glsl"
#include "cutout.glsl"

layout(location = 0) flat in uint triangle_plus_one;  // visibility.vert's
layout(location = 0) out float out_triangle;

// A 4 x 4 ordered (Bayer) dither, in [0, 1): the offset of a pixel's coverage count.
const float kDither[16] = float[16](0.0, 8.0, 2.0, 10.0, 12.0, 4.0, 14.0, 6.0, 3.0, 11.0, 1.0, 9.0, 15.0, 7.0, 13.0, 5.0);

// Alpha to coverage, dithered: the card keeps round-down(alpha x samples + the pixel's
// dither) of the pixel's samples. The fixed-function alpha to coverage gives every pixel of
// one alpha the same count, so a strand's soft alpha fell into samples + 1 flat tones (5 at
// MSAA 4: brows posterised at a close-up), and lavapipe's rounds up (alpha 0.3 kept 2 of 4
// samples: the brows denser than their texture); dithered, the counts of a pixel's neighbours
// average to its alpha (HeadRenderer.ACardsAlphaIsItsMeanCoverage). The same pixel always
// gets the same dither: renders stay deterministic.
void main() {
  uint t = triangle_plus_one - 1u;
  float alpha = coverage(t);
  const int samples = int(frame.pixel.w);
  // One sample: the alpha test at 0.5 (dithered, a single sample draws a halftone screen).
  ivec2 px = ivec2(gl_FragCoord.xy) & 3;
  float dither = samples > 1 ? (kDither[px.y * 4 + px.x] + 0.5) / 16.0 : 0.5;
  int count = clamp(int(floor(alpha * float(samples) + dither)), 0, samples);
  if (count == 0) discard;
  gl_SampleMask[0] = int((1u << uint(count)) - 1u);
  out_triangle = float(t + 1u);
}
