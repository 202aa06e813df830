// rig.json with its cage: the input is the JSON; the cage beside it is the seed rig's own
// (tests/fuzz/rig_cage.obj, the procedural head at 16 meridians), so mutated rigs reach the
// checks of indices, targets and jaw against a real mesh.
#include <filesystem>

#include "fuzz_input.h"
#include "head/rig_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace speechface;
  static const bool cage = [] {
    std::filesystem::copy_file(FUZZ_SOURCE_DIR "/tests/fuzz/rig_cage.obj", fuzz::scratch() / "cage.obj",
                               std::filesystem::copy_options::overwrite_existing);
    return true;
  }();
  (void)cage;
  const auto path = fuzz::write_input(data, size, "rig.json");
  return fuzz::expect_clear_errors([&] { head::read_rig(path); });
}
