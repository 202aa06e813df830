// The phone sets of generated corpora and the mapping from espeak-ng's phoneme
// mnemonics to them (docs/corpus-model.md lists both). English uses the 39 ARPAbet
// phones of the CMU dictionary without stress; Japanese the phoneme set of the ATR /
// Julius labels the paper's corpus used (a, i, ..., N, q, ky, sh, ts, ...).
// Silence is "sil" at both ends, "sp" for a pause inside an utterance.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "corpus/espeak_speech.h"

namespace speechface::corpus {

enum class Language { english, japanese };

// "en" / "ja"; throws Error for anything else.
Language parse_language(std::string_view code);
std::string language_code(Language language);
// The espeak-ng voice that speaks it ("en-us", "ja").
std::string espeak_voice_name(Language language);

// Every phone a generated corpus of this language may use, silences included.
const std::vector<std::string>& phone_set(Language language);

// A phone and the half-open sample range [start, end) it covers.
struct TimedPhone {
  std::string phone;
  int64_t start = 0;
  int64_t end = 0;
  bool word_start = false;  // the first phone of a word (phones_from_espeak sets it)
};

// Maps espeak's phoneme events (times in its samples) to phones of `language`. An espeak
// phoneme that is two phones (the diphthong + r of "air", a syllabic "@L") is split in
// equal halves. Pauses inside the speech become the short pause (PauseNames); the speech
// ends at the final event; events without speech give no phones (empty). `text` names the
// utterance in errors: an espeak mnemonic without a mapping throws Error, so a word list can
// never yield labels outside phone_set().
std::vector<TimedPhone> phones_from_espeak(Language language, const std::vector<EspeakPhoneme>& events,
                                           const std::string& text);

}  // namespace speechface::corpus
