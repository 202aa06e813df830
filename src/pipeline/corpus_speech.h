// A corpus folder's speech for the HMMs: the audio features and labelled phones of listed
// utterances, read through the one corpus reader (corpus::load_corpus), so face training and
// evaluation see exactly the files `corpus check` checked.
#pragma once
#include <string>
#include <vector>

#include "corpus/corpus.h"
#include "hmm/train.h"

namespace speechface::pipeline {

// `names` from corpus.train or corpus.test; on `threads` threads. Errors name the file.
std::vector<hmm::TrainingUtterance> load_speech(const corpus::Corpus& corpus, const std::vector<std::string>& names,
                                                int threads = 0);

}  // namespace speechface::pipeline
