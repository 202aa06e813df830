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
