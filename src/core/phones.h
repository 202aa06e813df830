// The silence phones, defined once for every module. A corpus names its own in corpus.toml
// (silence_phones); these are what a corpus or phone list means when it names none.
#pragma once
#include <string>
#include <vector>

namespace speechface {

// The leading / trailing silence first, then the short pause (the HTK convention).
inline const std::vector<std::string>& default_silence_phones() {
  static const std::vector<std::string> phones{"sil", "sp"};
  return phones;
}

// Every spelling of silence that scoring ignores besides a corpus's own: the paper's
// silB / silE, CMU's SIL, Kaldi's spn (HResults is given the same list with -e).
inline const std::vector<std::string>& silence_spellings() {
  static const std::vector<std::string> phones{"sil", "sp", "silB", "silE", "SIL", "spn"};
  return phones;
}

}  // namespace speechface
