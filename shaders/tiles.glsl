// Screen tiles: the shading pass's workgroups (local_size 16 x 8 in shade.glsl and
// fill_background.comp must match) and the lists triangle_setup/list_tiles build of them.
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
