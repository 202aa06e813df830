// Phone labels users already have: HTK .lab (phone- and state-level), Praat TextGrid
// (phones tier), and plain phone sequences without times (ljspeech/phones/*.txt).
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace speechface::hmm {

struct Label {
  int64_t start = -1;  // HTK units of 100 ns; -1 = no time (a sequence without times)
  int64_t end = -1;
  std::string name;
  int state = -1;      // 0-based emitting state for state-level labels, -1 = phone level
};

// HTK label file. Lines: "start end name [score [aux...]]" or just "name". A state-level
// file (as HVite -f writes) has lines "start end s2 [score] [phone [phone_score]]": the name
// "sN" (N >= 2, HTK's state numbering) gives state N-2, and the phone is taken from the
// first line of each phone (the 4th/5th field) and carried to its following states.
// Errors name file:line and what was expected (e.g. "start > end", "unknown line").
std::vector<Label> read_htk_lab(const std::filesystem::path& path);
// Writes "start end name" lines (or "start end sN name" on a state-level label's first
// state, "start end sN" after), or "name" lines for labels without times; atomically.
void write_htk_lab(const std::filesystem::path& path, const std::vector<Label>& labels);

// Praat TextGrid, long ("ooTextFile" with item [n]: ...) or short text format. Reads the
// interval tier named "phones" (or the first interval tier whose name contains "phone");
// empty intervals become "sil". Times are converted to HTK units.
std::vector<Label> read_textgrid_phones(const std::filesystem::path& path);

// Whitespace-separated phones, as ljspeech/phones/*.txt.
std::vector<std::string> read_phone_sequence(const std::filesystem::path& path);

// By extension: .lab (HTK), .TextGrid (Praat, any case), .txt (sequence, labels without
// times). Anything else is an Error naming the file.
std::vector<Label> read_labels(const std::filesystem::path& path);

// Drops ARPAbet stress digits: "AH0" -> "AH", "ER1" -> "ER"; other names unchanged.
std::string fold_stress(std::string_view phone);

}  // namespace speechface::hmm
