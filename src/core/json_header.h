// The header every speechface JSON file starts with: {"format": "<name>", "version": N, ...}.
// One reader of it, so that every file refuses a foreign or newer file the same way and no
// version number can break the reader (a version of 1e30 once overflowed an int cast).
#pragma once
#include <nlohmann/json_fwd.hpp>

#include <filesystem>
#include <string_view>

namespace speechface {

// Throws (naming `path`) unless `j` is an object whose "format" is `format` and whose
// "version", when present (`version_required` makes it required), is a whole number in
// 1..`newest_version`.
void check_json_header(const std::filesystem::path& path, const nlohmann::json& j, std::string_view format,
                       int newest_version, bool version_required = false);

}  // namespace speechface
