#include "core/json_header.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>

#include "core/error.h"

namespace speechface {

void check_json_header(const std::filesystem::path& path, const nlohmann::json& j, std::string_view format,
                       int newest_version, bool version_required) {
  const std::string expected_format = "\"format\" must be \"" + std::string(format) + "\"";
  if (!j.is_object()) fail_in_file(path, "expected a JSON object with " + expected_format);
  const auto f = j.find("format");
  if (f == j.end() || !f->is_string() || f->get_ref<const std::string&>() != format) fail_in_file(path, expected_format);
  const auto v = j.find("version");
  if (v == j.end()) {
    if (version_required) fail_in_file(path, "missing \"version\"");
    return;
  }
  // Read as the integer type the parser stored, never cast from a float: a float or a huge
  // integer is named, not converted (nlohmann compares unsigned with signed by casting).
  const bool whole_from_one = v->is_number_unsigned() ? v->get<std::uint64_t>() >= 1
                              : v->is_number_integer() && v->get<std::int64_t>() >= 1;
  if (!whole_from_one) fail_in_file(path, "\"version\": expected a whole number from 1, got " + v->dump());
  if (v->is_number_unsigned() ? v->get<std::uint64_t>() > static_cast<std::uint64_t>(newest_version)
                              : v->get<std::int64_t>() > newest_version)
    fail_in_file(path, "written by a newer speechface (version " + v->dump() + "; this one reads up to " +
                           std::to_string(newest_version) + ")");
}

}  // namespace speechface
