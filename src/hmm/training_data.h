// Training material from disk: a corpus folder (corpus.toml + train.list + wav/ + lab/,
// see ARCHITECTURE.md) or a folder laid out like ljspeech (wav/NAME.wav + phones/NAME.txt
// sequences without times). Features are the 25-dim front end; stress digits folded.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "core/phones.h"
#include "hmm/train.h"

namespace speechface::hmm {

struct DataFolder {
  std::vector<std::string> names;      // utterances, in list (or sorted) order
  std::vector<std::filesystem::path> wavs, labels;
  std::vector<std::string> silence_phones = default_silence_phones();  // corpus.toml's when given
  bool corpus = false;                 // corpus folder (true) or ljspeech layout
};

// `list` = "train" or "test" picks CORPUS/<list>.list (all utterances when absent);
// the ljspeech layout has no lists: every wav/NAME.wav with a phones/NAME.txt.
// Throws Error naming what is missing.
DataFolder find_data(const std::filesystem::path& dir, const std::string& list = "train");

// Reads audio and labels of every utterance of `folder` and
// computes features, on `threads` threads. Labels with times become frame segments.
std::vector<TrainingUtterance> load_utterances(const DataFolder& folder, int threads = 0);

}  // namespace speechface::hmm
