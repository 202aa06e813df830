// HResults-style scoring of phone recognition: a Levenshtein alignment of the reference
// and hypothesis sequences with HTK's weights, giving %Corr and %Acc.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "core/phones.h"
#include "hmm/labels.h"

namespace speechface::hmm {

struct ScoreResult {
  int n = 0;              // reference labels
  int correct = 0;        // H
  int substitutions = 0;  // S
  int deletions = 0;      // D
  int insertions = 0;     // I
  double percent_correct() const;  // 100 H / N
  double accuracy() const;         // 100 (H - I) / N
  ScoreResult& operator+=(const ScoreResult& other);
  // `hmm score --format json`: n, correct (%Corr), accuracy (%Acc), substitutions, deletions,
  // insertions.
  nlohmann::json to_json() const;
};

// Aligns hyp to ref with HTK's costs (substitution 10, deletion 7, insertion 7, match 0),
// as HResults does, and counts the operations.
ScoreResult score_sequences(const std::vector<std::string>& ref, const std::vector<std::string>& hyp);

// Names to score: stress folded, labels in `ignore` (silences, short pauses) dropped.
// State-level labels count once per phone (the first state's label).
std::vector<std::string> normalise_for_scoring(
    const std::vector<Label>& labels,
    const std::vector<std::string>& ignore = silence_spellings());

// Scores every reference label file in `ref_dir` (.lab, .txt, .TextGrid) against the
// hypothesis file of the same stem in `hyp_dir` (any of those extensions), both through
// normalise_for_scoring, and sums the counts. A reference without a hypothesis, a stem
// with two files, or a folder without label files is an Error naming them.
struct FolderScore {
  ScoreResult total;
  int files = 0;
};
FolderScore score_folders(const std::filesystem::path& ref_dir, const std::filesystem::path& hyp_dir);

}  // namespace speechface::hmm
