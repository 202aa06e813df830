// The evaluate job: the paper's Table 1 (METHOD.md part 7) for a model on a corpus. Every
// utterance of train.list (closed set) and test.list (open set) is decoded from the audio
// with content unknown and also forced-aligned; E per method, lip closure, phone accuracy.
#pragma once
#include <string>
#include <vector>

#include "corpus/corpus.h"
#include "face/evaluation.h"
#include "hmm/score.h"
#include "pipeline/model_folder.h"

namespace speechface::pipeline {

// One corpus list, decoded from the audio and forced-aligned.
struct EvaluatedList {
  std::vector<std::string> names;
  std::vector<face::EvalUtterance> decoded, forced;
  hmm::ScoreResult score;
};

struct Evaluation {
  EvaluatedList closed, open;
  face::TableResult table;
};

// `progress(list, done, total)` is called as utterances finish (from worker threads, one at
// a time); notes about left-out utterances go to `note`.
struct EvaluateOptions {
  int threads = 0;
  std::function<void(const std::string& list, std::size_t done, std::size_t total)> progress;
  std::function<void(const std::string&)> note;
};

EvaluatedList evaluate_list(const SpeechFaceModel& model, const corpus::Corpus& corpus, const std::string& list,
                            const EvaluateOptions& options = {});
Evaluation evaluate(const SpeechFaceModel& model, const corpus::Corpus& corpus, const EvaluateOptions& options = {});

// The utterance `name` as decoded from its audio (`face eval --plot`), looked up in the open
// set first, then the closed; null when neither list holds it.
const face::EvalUtterance* find_decoded(const Evaluation& evaluation, const std::string& name);

}  // namespace speechface::pipeline
