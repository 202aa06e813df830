#include "head/head_loader.h"

#include <gtest/gtest.h>

#include "head/subdiv.h"
#include "head/test_meshes.h"

namespace speechface::head {
namespace {

// A flat sheet, 20 units wide, of 8 x 8 quads.
Mesh sheet() {
  Mesh m;
  for (int j = 0; j <= 8; ++j)
    for (int i = 0; i <= 8; ++i) m.positions.emplace_back(2.5f * static_cast<float>(i), 2.5f * static_cast<float>(j), 0.0f);
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i) {
      const int a = j * 9 + i;
      m.face_vertices.insert(m.face_vertices.end(), {a, a + 1, a + 10, a + 9});
      m.face_sizes.push_back(4);
      m.face_group.push_back(0);
    }
  m.groups = {"sheet"};
  return m;
}

// Each part's shadow casters are two levels above where those stay on the surface (the
// flat sheet), else one level above (the cube, whose cage is far from its rounded limit).
TEST(BuildHead, ShadowCastersAreTheCoarsestLevelThatStaysOnTheSurface) {
  const HeadGeometry head = build_head({{"sheet", sheet(), 2, {}}, {"cube", test_meshes::cube(), 2, {}}});
  const Refined sheet_refined = refine(sheet(), 2), cube_refined = refine(test_meshes::cube(), 2);
  ASSERT_EQ(head.coarse_triangles.size(), sheet_refined.coarser_triangles.size() + cube_refined.coarse_triangles.size());
  // The sheet's come first, on its own vertices; the cube's after, on its.
  const uint32_t sheet_vertices = static_cast<uint32_t>(sheet_refined.refined_vertices);
  for (size_t k = 0; k < sheet_refined.coarser_triangles.size(); ++k)
    EXPECT_EQ(head.coarse_triangles[k], sheet_refined.coarser_triangles[k]);
  for (size_t k = 0; k < cube_refined.coarse_triangles.size(); ++k)
    EXPECT_EQ(head.coarse_triangles[sheet_refined.coarser_triangles.size() + k], sheet_vertices + cube_refined.coarse_triangles[k]);
}

}  // namespace
}  // namespace speechface::head
