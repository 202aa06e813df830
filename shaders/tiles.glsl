// Screen tiles: the shading pass's workgroups (16 x 8 pixels: 128 invocations in shade.glsl,
// 16 x 8 in fill_background.comp) and the lists triangle_setup/list_tiles build of them.
// On lavapipe every instruction of a shader runs for every invocation dispatched, on both
// sides of each branch, so a pixel of empty background costs what a pixel of face does
// unless it is never dispatched: the shading pass runs over the covered tiles only, and a
// trivial pass writes the background into empty ones that may not hold it yet.
const uint kTileWidth = 16u, kTileHeight = 8u;

// The tile-list buffer (uint): two VkDispatchIndirectCommand (covered, to clear), then the
// covered tiles' indices, then (from 6 + the tile count) those to clear.
const uint kCoveredArgs = 0u, kEmptyArgs = 3u, kFirstListed = 6u;

// The pixel of invocation `local` in tile `tile` (row-major, `across` tiles a row).
uvec2 tile_pixel(uint tile, uint across, uvec2 local) {
  return uvec2(tile % across, tile / across) * uvec2(kTileWidth, kTileHeight) + local;
}

// Where in its 16 x 8 tile invocation `index` of a 128-invocation workgroup shades: each 8
// consecutive invocations (one SIMD vector of lavapipe) cover a 4 x 2 block, whose pixels
// see more alike counts of triangles than a row of 8 does, so the shading pass's loops run
// fewer idle lanes (1 ms of 36 at 720p).
uvec2 tile_local(uint index) {
  return uvec2((index / 8u) % 4u * 4u + index % 4u, index / 32u * 2u + (index / 4u) % 2u);
}
