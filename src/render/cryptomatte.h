// Cryptomatte (Psyop's specification 1.1.0): each name's id is MurmurHash3_x86_32 of
// its UTF-8 bytes, seed 0, made a finite float by flipping one exponent bit when the
// exponent is all zeros or all ones ("uint32_to_float32"). A layer's EXR metadata lives
// under cryptomatte/<key>/, key the first 7 hex digits of the hash of the layer's name.
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "render/exr.h"

namespace speechface::render {

uint32_t cryptomatte_hash(const std::string& name);  // already exponent-adjusted
float cryptomatte_id(const std::string& name);       // the hash's bits as a float

// name, hash, conversion and manifest ({"name": "<8 hex digits>", ...}) of one layer.
std::vector<std::pair<std::string, std::string>> cryptomatte_metadata(const std::string& layer,
                                                                      const std::vector<std::string>& names);

// A matte read back from ranks: the coverage of `id` at every pixel, summed over the
// layer's <layer>NN.R/G/B/A channels (tests, and tools that pull a matte).
std::vector<float> cryptomatte_matte(const Image& image, const std::string& layer, float id);

}  // namespace speechface::render
