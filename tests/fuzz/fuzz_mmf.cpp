// HTK master macro files (hmmdefs.mmf of a model folder).
#include "fuzz_input.h"
#include "hmm/mmf.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace speechface;
  const auto path = fuzz::write_input(data, size, "hmmdefs.mmf");
  return fuzz::expect_clear_errors([&] { hmm::read_mmf(path); });
}
