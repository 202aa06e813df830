// A JSON file of a model folder (FUZZ_MODEL_FILE: bigram.json, boundaries.json), loaded with
// the shipped model's other files beside it (hmm::load_phone_model, as `animate` and
// `hmm recognize` load a model).
#include <filesystem>

#include "fuzz_input.h"
#include "hmm/phone_model.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace speechface;
  namespace fs = std::filesystem;
  static const fs::path model = [] {
    const fs::path dir = fuzz::scratch() / "model";
    fs::create_directories(dir);
    for (const char* f : {"hmmdefs.mmf", "info.json", "phones.list", "bigram.json"})
      fs::copy_file(fs::path(FUZZ_SOURCE_DIR) / "assets/model" / f, dir / f, fs::copy_options::overwrite_existing);
    return dir;
  }();
  fuzz::write_input(data, size, std::string("model/") + FUZZ_MODEL_FILE);
  return fuzz::expect_clear_errors([&] { hmm::load_phone_model(model); });
}
