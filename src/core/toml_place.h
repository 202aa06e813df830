// What every TOML reader (scenes, corpus.toml, marker bindings) says about a place in its
// file: the FileLoc of a node, and a "did you mean" for a key or value that is one or two
// typos away from one it knows.
#pragma once
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "core/error.h"

namespace speechface {

FileLoc toml_place(const std::filesystem::path& file, const toml::source_region& region);

// " (did you mean 'KEY'?)" for the closest of `known` within two edits, else "".
std::string did_you_mean(std::string_view word, const std::vector<std::string>& known);

// "expected one of A, B, C, got \"VALUE\"" plus the did_you_mean suggestion: what every
// reader says about a value outside its fixed set.
std::string expected_one_of(std::string_view value, const std::vector<std::string>& allowed);

// Levenshtein distance (insertions, deletions, substitutions).
std::size_t edit_distance(std::string_view a, std::string_view b);

}  // namespace speechface
