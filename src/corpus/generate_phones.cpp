#include "corpus/generate_phones.h"

#include <algorithm>
#include <map>

#include "core/error.h"
#include "core/phones.h"

namespace speechface::corpus {

namespace {

// The generator writes the default pause names (its corpus.toml lists them).
const PauseNames kPauses;

const std::vector<std::string> kEnglishPhones = {
    kPauses.silence, kPauses.short_pause,
    // vowels
    "AA", "AE", "AH", "AO", "AW", "AY", "EH", "ER", "EY", "IH", "IY", "OW", "OY", "UH", "UW",
    // consonants
    "B", "CH", "D", "DH", "F", "G", "HH", "JH", "K", "L", "M", "N", "NG", "P", "R", "S", "SH",
    "T", "TH", "V", "W", "Y", "Z", "ZH"};

const std::vector<std::string> kJapanesePhones = {
    kPauses.silence, kPauses.short_pause,
    "a", "i", "u", "e", "o", "a:", "i:", "u:", "e:", "o:",
    "N", "q",
    "k", "ky", "g", "gy", "s", "sh", "z", "j", "t", "ts", "ch", "d", "dy", "n", "ny",
    "h", "hy", "f", "b", "by", "p", "py", "m", "my", "r", "ry", "w", "y"};

// espeak-ng en-us mnemonic -> ARPAbet. Allophones espeak distinguishes (flapped t#,
// reduced vowels I2 / a#, the glottal stop of "button") fold into the CMU phoneme
// a dictionary would write; r-coloured and syllabic ones become two phones.
const std::map<std::string, std::vector<std::string>, std::less<>> kEnglishMap = {
    {"p", {"P"}}, {"b", {"B"}}, {"t", {"T"}}, {"t2", {"T"}}, {"t#", {"T"}}, {"?", {"T"}},
    {"d", {"D"}}, {"k", {"K"}}, {"g", {"G"}}, {"f", {"F"}}, {"v", {"V"}}, {"T", {"TH"}},
    {"D", {"DH"}}, {"s", {"S"}}, {"z", {"Z"}}, {"S", {"SH"}}, {"Z", {"ZH"}}, {"h", {"HH"}},
    {"tS", {"CH"}}, {"dZ", {"JH"}}, {"m", {"M"}}, {"n", {"N"}}, {"N", {"NG"}}, {"l", {"L"}},
    {"r", {"R"}}, {"w", {"W"}}, {"j", {"Y"}}, {"x", {"K"}},
    {"r-", {"R"}},  // an r espeak marks as syllable-final in running text ("printing")
    {"n-", {"AH", "N"}}, {"@L", {"AH", "L"}}, {"l-", {"AH", "L"}}, {"m-", {"AH", "M"}},
    {"i:", {"IY"}}, {"i", {"IY"}}, {"I", {"IH"}}, {"I2", {"IH"}}, {"I#", {"IH"}},
    {"eI", {"EY"}}, {"E", {"EH"}}, {"a", {"AE"}}, {"aa", {"AE"}}, {"0", {"AA"}},
    {"A:", {"AA"}}, {"A", {"AA"}}, {"O:", {"AO"}}, {"O", {"AO"}}, {"O2", {"AO"}},
    {"V", {"AH"}}, {"@", {"AH"}}, {"@2", {"AH"}}, {"@5", {"AH"}}, {"@-", {"AH"}},
    {"a#", {"AH"}}, {"U", {"UH"}}, {"u:", {"UW"}}, {"u", {"UW"}}, {"aU", {"AW"}},
    {"aI", {"AY"}}, {"OI", {"OY"}}, {"oU", {"OW"}}, {"o", {"OW"}}, {"3", {"ER"}},
    {"3:", {"ER"}}, {"A@", {"AA", "R"}}, {"O@", {"AO", "R"}}, {"o@", {"AO", "R"}},
    {"e@", {"EH", "R"}}, {"U@", {"UH", "R"}}, {"i@3", {"IH", "R"}}, {"i@", {"IH"}},
    {"I@", {"IH", "R"}}, {"aI@", {"AY", "AH"}}, {"aI3", {"AY", "ER"}}, {"aU@", {"AW", "ER"}},
    {"e", {"EH"}}, {"IR", {"IH", "R"}}, {"VR", {"ER"}}};

// espeak-ng ja mnemonic -> Japanese phoneme, before the context rules below.
const std::map<std::string, std::string, std::less<>> kJapaneseMap = {
    {"a", "a"}, {"i", "i"}, {"u", "u"}, {"e", "e"}, {"o", "o"}, {"a:", "a:"}, {"i:", "i:"},
    {"u:", "u:"}, {"e:", "e:"}, {"o:", "o:"}, {"N\\", "N"}, {"N", "N"}, {"u~", "N"}, {"i~", "N"}, {"a~", "N"}, {"e~", "N"}, {"o~", "N"},
    {"k", "k"}, {"g", "g"}, {"s", "s"}, {"s\\", "sh"}, {"z", "z"}, {"d_z\\", "j"},
    {"d_z", "z"}, {"t", "t"}, {"t_s", "ts"}, {"t_s\\", "ch"}, {"d", "d"}, {"n", "n"},
    {"h", "h"}, {"C", "hy"}, {"p\\", "f"}, {"b", "b"}, {"v", "b"}, {"p", "p"}, {"m", "m"},
    {"r`", "r"}, {"r", "r"}, {"4", "r"}, {"w", "w"}, {"j", "y"}};

const std::map<std::string, std::string, std::less<>> kJapanesePalatal = {
    {"k", "ky"}, {"g", "gy"}, {"n", "ny"}, {"m", "my"}, {"r", "ry"}, {"b", "by"},
    {"p", "py"}, {"h", "hy"}, {"hy", "hy"}, {"d", "dy"}, {"sh", "sh"}, {"ch", "ch"}, {"j", "j"}};

// espeak's pauses are "_", "_:", "_!" ...; "_j" is its palatalisation mark, not a pause.
bool is_pause(std::string_view name) { return !name.empty() && name.front() == '_' && name != "_j"; }

bool is_japanese_vowel(std::string_view p) {
  return p == "a" || p == "i" || p == "u" || p == "e" || p == "o";
}

bool is_japanese_obstruent(std::string_view p) {
  static const std::vector<std::string_view> obstruents = {
      "k", "ky", "g", "gy", "s", "sh", "z", "j", "t", "ts", "ch", "d", "dy", "h", "hy", "f",
      "b", "by", "p", "py"};
  return std::find(obstruents.begin(), obstruents.end(), p) != obstruents.end();
}

// The closure a geminate shares with its consonant: "t" before "ts" / "ch", "s" before "sh".
bool same_place(std::string_view first, std::string_view second) {
  if (first == second) return true;
  if (first == "t" && (second == "ts" || second == "ch")) return true;
  if (first == "s" && second == "sh") return true;
  if (first == "k" && second == "ky") return true;
  if (first == "p" && second == "py") return true;
  // espeak renders the closure of a geminate labial stop as an [h]-like segment ("ippai").
  if (first == "h" && (second == "p" || second == "t" || second == "k" || second == "py")) return true;
  return false;
}

struct Segment {
  std::string name;
  int64_t start;
  int64_t end;
  bool word_start;  // the first phoneme of a word
};

// espeak's events -> segments with ends; pauses at either end dropped (the generator
// adds its own silence), zero-length ones skipped, word boundaries kept as flags.
std::vector<Segment> speech_segments(const std::vector<EspeakPhoneme>& all_events) {
  std::vector<EspeakPhoneme> events;
  std::vector<bool> word_start;
  bool pending_word = false;
  for (const EspeakPhoneme& e : all_events) {
    if (e.name == kWordBoundary) {
      pending_word = true;
      continue;
    }
    events.push_back(e);
    word_start.push_back(pending_word && !is_pause(e.name));
    if (!is_pause(e.name)) pending_word = false;
  }
  std::vector<Segment> out;
  for (size_t i = 0; i + 1 < events.size(); ++i) {
    const int64_t end = events[i + 1].start_sample;
    if (end <= events[i].start_sample) {
      // espeak-ng times some phonemes with none of their own: a clause-final "l" after a
      // vowel ("well.", "tell,") starts where the pause does, its sound inside the vowel's
      // span. It is still said: it takes the last third of the phoneme before it (dropped, a
      // script's phones lacked it and the script check refused their recordings, issue 36).
      if (!is_pause(events[i].name) && !out.empty() && !is_pause(out.back().name) && out.back().end == events[i].start_sample &&
          out.back().end - out.back().start >= 3) {
        const int64_t end_before = out.back().end;
        out.back().end = out.back().start + 2 * (end_before - out.back().start) / 3;
        out.push_back({events[i].name, out.back().end, end_before, word_start[i]});
      }
      continue;
    }
    out.push_back({events[i].name, events[i].start_sample, end, word_start[i]});
  }
  while (!out.empty() && is_pause(out.back().name)) out.pop_back();
  while (!out.empty() && is_pause(out.front().name)) out.erase(out.begin());
  return out;
}

std::vector<TimedPhone> english_phones(const std::vector<Segment>& segments, const std::string& text) {
  std::vector<TimedPhone> out;
  for (const Segment& s : segments) {
    // ";" palatalises the consonant before it ("knew"): part of that phone.
    if (s.name == ";" && !out.empty()) {
      out.back().end = s.end;
      continue;
    }
    if (is_pause(s.name)) {
      if (out.empty() || out.back().phone != kPauses.short_pause) out.push_back({kPauses.short_pause, s.start, s.end});
      else out.back().end = s.end;
      continue;
    }
    const auto it = kEnglishMap.find(s.name);
    if (it == kEnglishMap.end())
      throw Error("espeak-ng phoneme '" + s.name + "' in \"" + text + "\" has no ARPAbet mapping");
    const auto& phones = it->second;
    const int64_t n = static_cast<int64_t>(phones.size());
    for (int64_t k = 0; k < n; ++k)
      out.push_back({phones[static_cast<size_t>(k)], s.start + (s.end - s.start) * k / n,
                     s.start + (s.end - s.start) * (k + 1) / n, s.word_start && k == 0});
  }
  return out;
}

std::vector<TimedPhone> japanese_phones(const std::vector<Segment>& segments, const std::string& text) {
  std::vector<TimedPhone> base;
  std::vector<bool> word_start;  // per entry of base
  for (const Segment& s : segments) {
    if (is_pause(s.name)) {
      base.push_back({kPauses.short_pause, s.start, s.end});
      word_start.push_back(false);
      continue;
    }
    if (s.name == "_j") {
      // espeak palatalises a consonant with a following "_j" event: merge it.
      auto palatal = base.empty() ? kJapanesePalatal.end() : kJapanesePalatal.find(base.back().phone);
      if (palatal == kJapanesePalatal.end())
        throw Error("espeak-ng palatalised a non-consonant in \"" + text + "\"");
      base.back().phone = palatal->second;
      base.back().end = s.end;
      continue;
    }
    const auto it = kJapaneseMap.find(s.name);
    if (it == kJapaneseMap.end())
      throw Error("espeak-ng phoneme '" + s.name + "' in \"" + text + "\" has no Japanese mapping");
    base.push_back({it->second, s.start, s.end, s.word_start});
    word_start.push_back(s.word_start);
  }
  std::vector<TimedPhone> out;
  for (size_t i = 0; i < base.size(); ++i) {
    TimedPhone p = base[i];
    const std::string next = i + 1 < base.size() ? base[i + 1].phone : "";
    // espeak's [C] is the palatal fricative of both "hi" and "hya": /h/ before /i/.
    if (p.phone == "hy" && (next == "i" || next == "i:")) p.phone = "h";
    // A nasal that starts no mora (not followed by a vowel) is the moraic nasal /N/.
    if ((p.phone == "n" || p.phone == "m") && !is_japanese_vowel(next) && next.find(':') == std::string::npos)
      p.phone = "N";
    // A closure held into the same consonant is the geminate /q/.
    if (is_japanese_obstruent(p.phone) && !next.empty() && is_japanese_obstruent(next) && same_place(p.phone, next))
      p.phone = "q";
    // Inside a word, two equal vowels (espeak's "u u" of "gyuunyuu") and o + u (the
    // long o of "toukyou", spelt with u) are one long vowel.
    if (!out.empty() && !word_start[i] && is_japanese_vowel(p.phone) &&
        (out.back().phone == p.phone || (out.back().phone == "o" && p.phone == "u"))) {
      out.back().phone += ":";
      out.back().end = p.end;
      continue;
    }
    if (p.phone == kPauses.short_pause && !out.empty() && out.back().phone == kPauses.short_pause) {
      out.back().end = p.end;
      continue;
    }
    out.push_back(p);
  }
  return out;
}

}  // namespace

Language parse_language(std::string_view code) {
  if (code == "en") return Language::english;
  if (code == "ja") return Language::japanese;
  throw Error("unknown language '" + std::string(code) + "': expected en or ja");
}

std::string language_code(Language language) { return language == Language::english ? "en" : "ja"; }

std::string espeak_voice_name(Language language) { return language == Language::english ? "en-us" : "ja"; }

const std::vector<std::string>& phone_set(Language language) {
  return language == Language::english ? kEnglishPhones : kJapanesePhones;
}

std::vector<TimedPhone> phones_from_espeak(Language language, const std::vector<EspeakPhoneme>& events,
                                           const std::string& text) {
  const std::vector<Segment> segments = speech_segments(events);
  if (segments.empty()) return {};
  return language == Language::english ? english_phones(segments, text) : japanese_phones(segments, text);
}

}  // namespace speechface::corpus
