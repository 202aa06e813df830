// Labels: HTK .lab (HLabel's grammar) and Praat TextGrid (short and long forms), through
// read_labels as corpus and HMM training read them; FUZZ_LABEL_EXT picks the format.
#include "fuzz_input.h"
#include "hmm/labels.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace speechface;
  const auto path = fuzz::write_input(data, size, std::string("input.") + FUZZ_LABEL_EXT);
  return fuzz::expect_clear_errors([&] { hmm::read_labels(path); });
}
