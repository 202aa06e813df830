#include "pipeline/corpus_speech.h"

#include "hmm/training_data.h"

namespace speechface::pipeline {

std::vector<hmm::TrainingUtterance> load_speech(const corpus::Corpus& corpus, const std::vector<std::string>& names,
                                                int threads) {
  hmm::DataFolder folder;
  folder.corpus = true;
  folder.silence_phones = corpus.silence_phones;
  for (const std::string& n : names) {
    folder.names.push_back(n);
    folder.wavs.push_back(corpus.wav(n));
    folder.labels.push_back(corpus.lab(n));
  }
  return hmm::load_utterances(folder, threads);
}

}  // namespace speechface::pipeline
