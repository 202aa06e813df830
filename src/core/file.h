// Reading a user's file, the one way every reader does it. Files come from other people
// (scenes, animations, rigs, scripts travel between studios and farms), so before any
// library sees one it must be a regular file, not a folder, FIFO or device (a FIFO blocks
// a reader for ever, /dev/zero feeds it without end), and no larger than what a file of its
// kind can sensibly be: the limits below, listed with the rest in docs/reliability.md.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace speechface {

inline constexpr std::uintmax_t kMiB = std::uintmax_t{1} << 20;
inline constexpr std::uintmax_t kMaxTextFileBytes = std::uintmax_t{1} << 31;  // 2 GiB: any text file
inline constexpr std::uintmax_t kMaxSceneFileBytes = 16 * kMiB;               // a scene file (TOML)
inline constexpr std::uintmax_t kMaxScriptFileBytes = 1 * kMiB;               // a script (--text-file)
inline constexpr std::uintmax_t kMaxAnimationFileBytes = 1024 * kMiB;         // an animation (JSON/CSV)
inline constexpr std::uintmax_t kMaxImageFileBytes = 2048 * kMiB;             // an image (EXR, HDR, PNG)
inline constexpr std::uintmax_t kMaxAudioFileBytes = std::uintmax_t{8} << 30; // a recording: 8 GiB

// Checks that `path` is a regular file (symbolic links followed) of at most `max_bytes`
// and returns its size. `what` says what it should be ("the scene file") for the error:
// "PATH: cannot open WHAT: it is a FIFO, expected a regular file". Throws Error.
std::uintmax_t require_regular_file(const std::filesystem::path& path, std::string_view what,
                                    std::uintmax_t max_bytes = kMaxTextFileBytes);

// `path`'s extension in lower case (".glb" for "Head.GLB"): how formats are told apart.
std::string lower_extension(const std::filesystem::path& path);

// The bytes of `path`, after require_regular_file. Throws Error.
std::string read_file(const std::filesystem::path& path, std::string_view what = "the file",
                      std::uintmax_t max_bytes = kMaxTextFileBytes);

}  // namespace speechface
