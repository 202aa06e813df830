// WAV (any libsndfile format) through the product's reading path: decode, mix, resample.
#include "audio/audio.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace speechface;
  const auto path = fuzz::write_input(data, size, "input.wav");
  return fuzz::expect_clear_errors([&] { audio::read_speech(path); });
}
