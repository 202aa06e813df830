// Small meshes for the head module's tests.
#pragma once
#include "head/mesh.h"

namespace speechface::head::test_meshes {

// The unit cube [-1,1]^3, outward-facing (counter-clockwise seen from outside) quads, one
// group "cube", no UVs.
inline Mesh cube() {
  Mesh m;
  for (int i = 0; i < 8; ++i)
    m.positions.emplace_back(i & 1 ? 1.f : -1.f, i & 2 ? 1.f : -1.f, i & 4 ? 1.f : -1.f);
  m.face_vertices = {0, 2, 3, 1, 4, 5, 7, 6, 0, 1, 5, 4, 2, 6, 7, 3, 0, 4, 6, 2, 1, 3, 7, 5};
  m.face_sizes.assign(6, 4);
  m.face_group.assign(6, 0);
  m.groups = {"cube"};
  return m;
}

}  // namespace speechface::head::test_meshes
