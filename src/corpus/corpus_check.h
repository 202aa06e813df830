// `speechface corpus check`: everything that would make training on a corpus fail or
// quietly go wrong, found before training starts (thresholds in docs/marker-formats.md).
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "corpus/corpus.h"

namespace speechface::corpus {

struct CheckOptions {
  double max_gap_seconds = 0.1;  // longer marker gaps are not interpolated: warned about
};

struct UtteranceSummary {
  std::string name, set;  // set: "train" or "test"
  double audio_seconds = 0, marker_seconds = 0, label_end_seconds = 0;
  int audio_rate = 0;
  double marker_rate = 0;
  int marker_frames = 0;
  int gap_frames = 0;  // frame x marker entries missing among the corpus's markers
  int long_gaps = 0;
};

struct CheckReport {
  std::string corpus, language;
  int train = 0, test = 0;
  std::vector<UtteranceSummary> utterances;
  std::vector<std::string> training_phones;  // sorted
  std::vector<std::string> errors, warnings;
  bool ok() const { return errors.empty(); }
  nlohmann::json to_json() const;
  std::string to_text() const;
};

CheckReport check_corpus(const Corpus& corpus, const CheckOptions& options = {});

}  // namespace speechface::corpus
