// Marker bindings (binding.toml) on a fixed mesh: a cube with the default head's group.
#include "fuzz_input.h"
#include "head/mesh.h"
#include "rig/binding.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace speechface;
  static const head::Mesh cube = [] {
    head::Mesh m;
    for (int i = 0; i < 8; ++i) m.positions.emplace_back(i & 1 ? 1.f : -1.f, i & 2 ? 1.f : -1.f, i & 4 ? 1.f : -1.f);
    m.face_vertices = {0, 2, 3, 1, 4, 5, 7, 6, 0, 1, 5, 4, 2, 6, 7, 3, 0, 4, 6, 2, 1, 3, 7, 5};
    m.face_sizes.assign(6, 4);
    m.face_group.assign(6, 0);
    m.groups = {"skin"};
    return m;
  }();
  const auto path = fuzz::write_input(data, size, "binding.toml");
  return fuzz::expect_clear_errors([&] { rig::read_binding(path, cube); });
}
