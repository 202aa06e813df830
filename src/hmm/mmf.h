// HTK Master Macro File (MMF), text form: what HTK's HERest/HHEd and HTS read and write.
// Read: ~o global options, ~h models, ~s shared states, ~t shared transitions, ~v / ~u
// variance and mean macros (~v "varFloor1" becomes HmmSet::variance_floor), ~m mixture
// macros; one stream, diagonal covariance. Keywords are case-insensitive as in HTK.
// Write: HTK's own layout (%e numbers, one vector a line); write -> read -> write gives
// the same bytes. ~u/~m sharing is expanded on read (not written back as macros).
#pragma once
#include <filesystem>
#include <string>
#include <string_view>

#include "hmm/hmm_set.h"

namespace speechface::hmm {

// Throws Error("file:line:column: expected ..., found ...") on anything it cannot read.
HmmSet parse_mmf(std::string_view text, const std::string& file_name);
HmmSet read_mmf(const std::filesystem::path& path);

std::string format_mmf(const HmmSet& set);
void write_mmf(const std::filesystem::path& path, const HmmSet& set);  // atomic

}  // namespace speechface::hmm
