// face.json, the face half of a model folder.
#include "face/model_file.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace speechface;
  const auto path = fuzz::write_input(data, size, "face.json");
  return fuzz::expect_clear_errors([&] { face::read_face_model(path.parent_path()); });
}
