// The paper's marker layout, one definition for the whole product: 5 markers around the
// outer lip contour, 7 on the cheek, 2 on the forehead (the subject's left half face,
// mirrored by symmetry), then 4 head markers on rigid parts. Where each sits:
// docs/corpus-model.md (generated corpora) and docs/head-model.md (the default head).
#pragma once
#include <array>
#include <string>
#include <vector>

namespace speechface {

const std::vector<std::string>& face_marker_names();  // lip_upper ... forehead_2 (14)
const std::vector<std::string>& head_marker_names();  // head_1 ... head_4

// The cheek and forehead markers (cheek_1 ... forehead_2, in face_marker_names order)
// relative to the stomion, the midline point where the closed lips meet: mm, +x the
// subject's left, +y up, +z forward. The corpus generator's average speaker places them
// here and the default head aims its binding at them, so a model trained on a generated
// corpus lines up with the head. The lip markers sit on each face's own lip contour.
struct MarkerSite {
  const char* name;
  std::array<double, 3> from_stomion;
  const char* where;  // anatomical description
};
const std::vector<MarkerSite>& cheek_and_forehead_sites();

}  // namespace speechface
