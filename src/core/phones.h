// The silence phones, defined once for every module. A corpus names its own in corpus.toml
// (silence_phones), a model keeps the names it was trained with (PauseNames in its HMM set);
// the defaults here are what a corpus, a phone list or a generator means when it names none.
#pragma once
#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

namespace speechface {

// The two roles a non-speech phone can have (the HTK convention): the silence that opens and
// closes every utterance, and the optional short pause between words (a tee model that may
// take no frame). A model trained on the paper's ["silB", "silE", "sp"] or on ["pau"] keeps its
// own names here, and every script, alignment and generator asks this type for them.
struct PauseNames {
  std::string silence = "sil";
  std::string short_pause = "sp";

  bool is_pause(std::string_view phone) const { return phone == silence || phone == short_pause; }

  // From a corpus's silence_phones: the first is the leading / trailing silence; the short
  // pause is "sp" when listed (["silB", "silE", "sp"] keeps silE an ordinary model), else the
  // last entry when there are two or more; with one entry the short pause keeps the default
  // name (a set without such a model simply has no short pause).
  static PauseNames from_silence_phones(const std::vector<std::string>& silence_phones) {
    PauseNames names;
    if (silence_phones.empty()) return names;
    names.silence = silence_phones.front();
    const bool lists_default = std::find(silence_phones.begin(), silence_phones.end(), names.short_pause) !=
                               silence_phones.end();
    if (!lists_default && silence_phones.size() > 1) names.short_pause = silence_phones.back();
    return names;
  }
};

// The silence first, then the short pause: a corpus's silence_phones when corpus.toml names none.
inline const std::vector<std::string>& default_silence_phones() {
  static const std::vector<std::string> phones{PauseNames{}.silence, PauseNames{}.short_pause};
  return phones;
}

// Every spelling of silence that scoring ignores besides a corpus's own: the paper's
// silB / silE, CMU's SIL, Kaldi's spn (HResults is given the same list with -e).
inline const std::vector<std::string>& silence_spellings() {
  static const std::vector<std::string> phones{PauseNames{}.silence, PauseNames{}.short_pause, "silB", "silE", "SIL", "spn"};
  return phones;
}

}  // namespace speechface
