// Training material for the HMMs: a list of utterances (audio + label files) read into
// 25-dim features and phone sequences, stress digits folded. Which files make a corpus is
// not hmm's business: pipeline/corpus_speech.h reads corpus folders (and the LJ Speech
// layout) and hands the list here.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "core/phones.h"
#include "hmm/train.h"

namespace speechface::hmm {

struct UtteranceFiles {
  std::vector<std::string> names;  // utterances, in list order
  std::vector<std::filesystem::path> wavs, labels;
  std::vector<std::string> silence_phones = default_silence_phones();  // the corpus's

  size_t size() const { return names.size(); }
  void add(std::string name, std::filesystem::path wav, std::filesystem::path label);
};

// Reads audio and labels of every utterance and computes features, on `threads` threads.
// Labels with times become frame segments. Errors name the file.
std::vector<TrainingUtterance> load_utterances(const UtteranceFiles& files, int threads = 0);

}  // namespace speechface::hmm
