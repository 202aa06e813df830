#include "hmm/score.h"

#include <algorithm>
#include <cctype>
#include <map>

#include <nlohmann/json.hpp>

#include "core/error.h"

namespace speechface::hmm {

double ScoreResult::percent_correct() const { return n > 0 ? 100.0 * correct / n : 0.0; }
double ScoreResult::accuracy() const { return n > 0 ? 100.0 * (correct - insertions) / n : 0.0; }

nlohmann::json ScoreResult::to_json() const {
  return {{"n", n},
          {"correct", percent_correct()},
          {"accuracy", accuracy()},
          {"substitutions", substitutions},
          {"deletions", deletions},
          {"insertions", insertions}};
}

ScoreResult& ScoreResult::operator+=(const ScoreResult& o) {
  n += o.n;
  correct += o.correct;
  substitutions += o.substitutions;
  deletions += o.deletions;
  insertions += o.insertions;
  return *this;
}

ScoreResult score_sequences(const std::vector<std::string>& ref, const std::vector<std::string>& hyp) {
  // HResults' penalties: a substitution costs less than a deletion plus an insertion, so
  // a wrong phone is counted as one error, not two.
  constexpr int kSub = 10, kDel = 7, kIns = 7;
  const size_t R = ref.size(), H = hyp.size();
  enum Move : unsigned char { kDiagonal, kDelete, kInsert };
  std::vector<int> cost((R + 1) * (H + 1));
  std::vector<Move> move((R + 1) * (H + 1));
  auto at = [H](size_t i, size_t j) { return i * (H + 1) + j; };
  for (size_t i = 0; i <= R; ++i) {
    for (size_t j = 0; j <= H; ++j) {
      if (i == 0 && j == 0) {
        cost[0] = 0;
        continue;
      }
      // Ties go to the diagonal, then deletion, then insertion: a fixed order keeps the
      // counts reproducible.
      int best = -1;
      Move m = kDiagonal;
      if (i > 0 && j > 0) {
        best = cost[at(i - 1, j - 1)] + (ref[i - 1] == hyp[j - 1] ? 0 : kSub);
        m = kDiagonal;
      }
      if (i > 0 && (best < 0 || cost[at(i - 1, j)] + kDel < best)) {
        best = cost[at(i - 1, j)] + kDel;
        m = kDelete;
      }
      if (j > 0 && (best < 0 || cost[at(i, j - 1)] + kIns < best)) {
        best = cost[at(i, j - 1)] + kIns;
        m = kInsert;
      }
      cost[at(i, j)] = best;
      move[at(i, j)] = m;
    }
  }
  ScoreResult r;
  r.n = static_cast<int>(R);
  for (size_t i = R, j = H; i > 0 || j > 0;) {
    switch (move[at(i, j)]) {
      case kDiagonal:
        ++(ref[i - 1] == hyp[j - 1] ? r.correct : r.substitutions);
        --i;
        --j;
        break;
      case kDelete:
        ++r.deletions;
        --i;
        break;
      case kInsert:
        ++r.insertions;
        --j;
        break;
    }
  }
  return r;
}

std::vector<std::string> normalise_for_scoring(const std::vector<Label>& labels, const std::vector<std::string>& ignore) {
  std::vector<std::string> names;
  for (size_t i = 0; i < labels.size(); ++i) {
    const Label& l = labels[i];
    const bool later_state = l.state > 0 && i > 0 && labels[i - 1].name == l.name && labels[i - 1].state >= 0 &&
                             labels[i - 1].state < l.state;
    if (later_state) continue;
    std::string name = fold_stress(l.name);
    if (std::find(ignore.begin(), ignore.end(), name) != ignore.end()) continue;
    names.push_back(std::move(name));
  }
  return names;
}

namespace {
namespace fs = std::filesystem;

bool is_label_file(const fs::path& p) {
  std::string ext = p.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".lab" || ext == ".txt" || ext == ".textgrid";
}

// stem -> file, for the label files directly inside `dir`.
std::map<std::string, fs::path> label_files(const fs::path& dir, const char* role) {
  if (!fs::is_directory(dir)) throw Error(std::string(role) + " folder " + dir.string() + " does not exist");
  std::map<std::string, fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!entry.is_regular_file() || !is_label_file(entry.path())) continue;
    const std::string stem = entry.path().stem().string();
    if (auto [it, added] = files.emplace(stem, entry.path()); !added) {
      throw Error(std::string(role) + " folder has two label files for " + stem + ": " + it->second.string() + " and " +
                  entry.path().string());
    }
  }
  return files;
}

}  // namespace

FolderScore score_folders(const fs::path& ref_dir, const fs::path& hyp_dir) {
  const auto refs = label_files(ref_dir, "reference");
  if (refs.empty()) throw Error("reference folder " + ref_dir.string() + " has no .lab, .txt or .TextGrid files");
  const auto hyps = label_files(hyp_dir, "hypothesis");
  FolderScore score;
  for (const auto& [stem, ref] : refs) {
    const auto hyp = hyps.find(stem);
    if (hyp == hyps.end()) {
      throw Error("no hypothesis for " + ref.string() + ": expected " + (hyp_dir / (stem + ".lab")).string() +
                  " (or .txt, .TextGrid)");
    }
    score.total += score_sequences(normalise_for_scoring(read_labels(ref)), normalise_for_scoring(read_labels(hyp->second)));
    ++score.files;
  }
  return score;
}

}  // namespace speechface::hmm
