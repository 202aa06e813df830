#include "corpus/wordlists.h"

#include <cctype>
#include <sstream>

namespace speechface::corpus {

namespace {

constexpr const char* kEnglishTrain =
#include "corpus/wordlists/en_train.inc"
    ;
constexpr const char* kEnglishTest =
#include "corpus/wordlists/en_test.inc"
    ;
constexpr const char* kEnglishSentences =
#include "corpus/wordlists/en_sentences.inc"
    ;
constexpr const char* kJapaneseTrain =
#include "corpus/wordlists/ja_train.inc"
    ;
constexpr const char* kJapaneseTest =
#include "corpus/wordlists/ja_test.inc"
    ;
constexpr const char* kJapaneseSentences =
#include "corpus/wordlists/ja_sentences.inc"
    ;

// Lowercase ASCII letters and digits only, for file names.
std::string ascii_name(const std::string& s) {
  std::string out;
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalnum(u) && u < 128) out += static_cast<char>(std::tolower(u));
  }
  return out;
}

// One prompt a line: "text" or "text<TAB>romaji"; '#' lines and blank lines skipped.
std::vector<Prompt> parse(const char* embedded) {
  std::vector<Prompt> out;
  std::istringstream in(embedded);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line.front() == '#') continue;
    const size_t tab = line.find('\t');
    Prompt p;
    p.text = line.substr(0, tab);
    p.name = ascii_name(tab == std::string::npos ? p.text : line.substr(tab + 1));
    out.push_back(std::move(p));
  }
  return out;
}

PromptList sentences(const char* embedded) {
  std::vector<Prompt> all = parse(embedded);
  PromptList list;
  const size_t train_count = (all.size() * 2 + 2) / 3;
  for (size_t i = 0; i < all.size(); ++i) {
    all[i].name = std::to_string(i + 1).insert(0, 1, 's');  // "s" + ... trips GCC 12's -Wrestrict
    (i < train_count ? list.train : list.test).push_back(all[i]);
  }
  return list;
}

}  // namespace

const PromptList& word_prompts(Language language) {
  static const PromptList english{parse(kEnglishTrain), parse(kEnglishTest)};
  static const PromptList japanese{parse(kJapaneseTrain), parse(kJapaneseTest)};
  return language == Language::english ? english : japanese;
}

const PromptList& sentence_prompts(Language language) {
  static const PromptList english = sentences(kEnglishSentences);
  static const PromptList japanese = sentences(kJapaneseSentences);
  return language == Language::english ? english : japanese;
}

}  // namespace speechface::corpus
