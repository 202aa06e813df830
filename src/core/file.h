// Reading a whole user file, the one way every reader does it: a missing file, a folder
// where a file was expected and an unreadable one each get an error naming the path, and a
// file larger than the caller's bound is refused before anything is allocated for it.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace speechface {

inline constexpr std::uintmax_t kMaxTextFileBytes = std::uintmax_t{1} << 31;  // 2 GiB

// The bytes of `path`. `what` says what the file should be ("the scene file"), for the
// error: "PATH: cannot open WHAT: no such file". Throws Error.
std::string read_file(const std::filesystem::path& path, std::string_view what = "the file",
                      std::uintmax_t max_bytes = kMaxTextFileBytes);

}  // namespace speechface
