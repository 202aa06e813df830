#include "core/error.h"

namespace speechface {

std::string FileLoc::str() const {
  // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on `s += ":" + to_string(n)`.
  std::string s = file;
  if (line > 0) {
    s += ':';
    s += std::to_string(line);
    if (column > 0) {
      s += ':';
      s += std::to_string(column);
    }
  }
  return s;
}

void fail_in_file(const std::filesystem::path& path, const std::string& message) {
  throw Error(FileLoc{path.string()}, message);
}

}  // namespace speechface
