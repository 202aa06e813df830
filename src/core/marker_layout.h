// The paper's marker layout, one definition for the whole product: 5 markers around the
// outer lip contour, 7 on the cheek, 2 on the forehead (the subject's left half face,
// mirrored by symmetry), then 4 head markers on rigid parts. Where each sits:
// docs/corpus-model.md (generated corpora) and docs/head-model.md (the default head).
#pragma once
#include <string>
#include <vector>

namespace speechface {

const std::vector<std::string>& face_marker_names();  // lip_upper ... forehead_2 (14)
const std::vector<std::string>& head_marker_names();  // head_1 ... head_4

}  // namespace speechface
