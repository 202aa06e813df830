// OBJ meshes and the mesh check every rig and refinement runs first.
#include "fuzz_input.h"
#include "head/mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace speechface;
  const auto path = fuzz::write_input(data, size, "input.obj");
  return fuzz::expect_clear_errors([&] {
    const head::Mesh mesh = head::read_obj(path);
    head::check_mesh(mesh);
  });
}
