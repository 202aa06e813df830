// Speech from the espeak-ng library: the samples it synthesises and the phoneme events
// that say where each of its phonemes starts in that sample stream. Each call runs the
// library in a short-lived child process, because espeak-ng carries state from one
// synthesis to the next and the same text must give the same bytes whatever came before.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace speechface::corpus {

struct EspeakVoice {
  std::string name = "en-us";  // espeak voice, optionally with a variant: "en-us+m3"
  int rate_wpm = 160;          // espeakRATE, 80..450
  int pitch = 50;              // espeakPITCH, 0..100
  int pitch_range = 50;        // espeakRANGE, 0..100
};

// One espeak phoneme as its event reports it: the espeak mnemonic ("aI", "t_s\", "_:")
// and the index of its first sample. A word's start is reported as kWordBoundary.
inline constexpr const char* kWordBoundary = "|";

struct EspeakPhoneme {
  std::string name;
  int64_t start_sample = 0;
};

struct EspeakUtterance {
  int sample_rate = 0;           // espeak's native rate (22050 for its voices)
  std::vector<int16_t> samples;  // mono
  std::vector<EspeakPhoneme> phonemes;  // in time order; the last one ("_") ends the speech
};

// Synthesises `text` (UTF-8) with `voice`. Throws Error when espeak-ng cannot be
// initialised, does not know the voice, or fails to synthesise. Deterministic: the same
// text and voice give the same samples and events, in any order, in any process.
// Forks: call it from a process whose other threads do not hold locks the child needs
// (the product's commands are single-threaded while they generate).
EspeakUtterance synthesize_with_espeak(const std::string& text, const EspeakVoice& voice);

}  // namespace speechface::corpus
