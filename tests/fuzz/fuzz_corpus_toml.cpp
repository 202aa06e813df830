// corpus.toml of a corpus folder (with an empty train.list beside it, so parsing is reached
// and the list check answers after it).
#include <fstream>

#include "corpus/corpus.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace speechface;
  static const bool list = [] {
    std::ofstream(fuzz::scratch() / "train.list") << "";
    return true;
  }();
  (void)list;
  const auto path = fuzz::write_input(data, size, "corpus.toml");
  return fuzz::expect_clear_errors([&] { corpus::load_corpus(path.parent_path()); });
}
