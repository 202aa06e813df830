// Marker files: C3D (every processor type), TRC and CSV, by extension as `markers info`
// reads them; FUZZ_MARKER_EXT picks the extension at build time.
#include "fuzz_input.h"
#include "markers/markers.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace speechface;
  const auto path = fuzz::write_input(data, size, std::string("input.") + FUZZ_MARKER_EXT);
  return fuzz::expect_clear_errors([&] { markers::read_markers(path); });
}
