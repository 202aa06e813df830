// Phone labels users already have: HTK .lab (phone- and state-level), Praat TextGrid
// (phones tier), and plain phone sequences without times (ljspeech/phones/*.txt).
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/phones.h"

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

// Label times <-> feature frames. A frame belongs to the phone in which its analysis
// window's centre lies (audio::frame_time: t * 10 ms + 16 ms, the same instant face markers
// are matched to), so a boundary at time T starts at the first frame whose centre is at or
// after T, and a boundary before frame b is written half-way between the centres of frames
// b - 1 and b (b * 10 ms + 11 ms). HTK itself uses frame t = [t, t + 1) x 10 ms, which puts
// acoustic boundaries 11 ms early (docs/benchmarks.md, "Boundaries"); a label written here
// and read back gives the same frames.
int frame_at_label_time(int64_t units);
// Frame 0 is time 0; no time is after frames x 10 ms (the end of the audio), so a boundary
// before the last frame is written at the end.
int64_t label_time_at_frame(int frame, int frames);

// Praat TextGrid, long ("ooTextFile" with item [n]: ...) or short text format. Reads the
// interval tier named "phones" (or the first interval tier whose name contains "phone");
// empty intervals become `pauses.silence` (the corpus's own silence). Times are converted to
// HTK units.
std::vector<Label> read_textgrid_phones(const std::filesystem::path& path, const PauseNames& pauses = {});

// Whitespace-separated phones, as ljspeech/phones/*.txt.
std::vector<std::string> read_phone_sequence(const std::filesystem::path& path);

// By extension: .lab (HTK), .TextGrid (Praat, any case), .txt (sequence, labels without
// times). Anything else is an Error naming the file. The one label reader: training,
// `corpus check`, `corpus make --audio-from` and scoring all read labels through it.
std::vector<Label> read_labels(const std::filesystem::path& path, const PauseNames& pauses = {});

// Drops ARPAbet stress digits: "AH0" -> "AH", "ER1" -> "ER"; other names unchanged.
std::string fold_stress(std::string_view phone);

}  // namespace speechface::hmm
