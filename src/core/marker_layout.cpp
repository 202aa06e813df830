#include "core/marker_layout.h"

namespace speechface {

const std::vector<std::string>& face_marker_names() {
  static const std::vector<std::string> names = {
      "lip_upper", "lip_lower", "lip_corner", "lip_upper_side", "lip_lower_side",
      "cheek_1",   "cheek_2",   "cheek_3",    "cheek_4",        "cheek_5",
      "cheek_6",   "cheek_7",   "forehead_1", "forehead_2"};
  return names;
}

const std::vector<std::string>& head_marker_names() {
  static const std::vector<std::string> names = {"head_1", "head_2", "head_3", "head_4"};
  return names;
}

}  // namespace speechface

namespace speechface {

const std::vector<MarkerSite>& cheek_and_forehead_sites() {
  static const std::vector<MarkerSite> sites = {
      {"cheek_1", {36, 14, -16}, "beside the nose wing, top of the nasolabial fold"},
      {"cheek_2", {38, -4, -18}, "lateral to the left mouth corner"},
      {"cheek_3", {28, -22, -12}, "chin, beside the mentolabial sulcus"},
      {"cheek_4", {52, 10, -30}, "mid cheek"},
      {"cheek_5", {50, -16, -30}, "lower cheek over the mandible"},
      {"cheek_6", {55, 34, -28}, "over the cheekbone"},
      {"cheek_7", {62, -8, -55}, "over the masseter, near the jaw angle"},
      {"forehead_1", {18, 102, -5}, "forehead, above the left brow, inner"},
      {"forehead_2", {45, 97, -20}, "forehead, above the left brow, outer"},
  };
  return sites;
}

}  // namespace speechface
