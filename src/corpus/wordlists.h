// The word and sentence lists `speechface corpus make` speaks, committed as text in
// src/corpus/wordlists/ and compiled into the program (no data files to install).
#pragma once
#include <string>
#include <vector>

#include "corpus/generate_phones.h"

namespace speechface::corpus {

struct Prompt {
  std::string text;  // what espeak-ng reads (UTF-8)
  std::string name;  // ASCII, for utterance names ("apple", "kasa", "s012")
};

struct PromptList {
  std::vector<Prompt> train;  // the "closed" set
  std::vector<Prompt> test;   // the "open" set
};

// Words: >= 216 training and >= 100 test words per language, disjoint.
const PromptList& word_prompts(Language language);
// Sentences: the first two thirds train, the rest test.
const PromptList& sentence_prompts(Language language);

}  // namespace speechface::corpus
