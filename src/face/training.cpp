#include "face/training.h"

#include <algorithm>
#include <cstdlib>

#include "core/error.h"

namespace speechface::face {

namespace {
// Alignment and markers come from different files and rates: cut the few frames one has
// more than the other, refuse anything that looks like a different utterance.
std::vector<Eigen::MatrixXd> trimmed_markers(const std::vector<AlignedFaceUtterance>& utterances, int max_length_mismatch) {
  std::vector<Eigen::MatrixXd> markers;
  for (const AlignedFaceUtterance& u : utterances) {
    if (u.phone.size() != u.state.size())
      throw Error("face training: utterance '" + u.name + "': " + std::to_string(u.phone.size()) +
                  " phone labels but " + std::to_string(u.state.size()) + " states");
    const Eigen::Index aligned = static_cast<Eigen::Index>(u.phone.size());
    if (std::abs(aligned - u.markers.rows()) > max_length_mismatch)
      throw Error("face training: utterance '" + u.name + "': " + std::to_string(aligned) +
                  " aligned frames but " + std::to_string(u.markers.rows()) +
                  " marker frames (markers must be resampled to the 100 Hz feature rate)");
    if (!markers.empty() && u.markers.cols() != markers.front().cols())
      throw Error("face training: utterance '" + u.name + "' has " + std::to_string(u.markers.cols()) +
                  " marker values per frame, the first utterance " + std::to_string(markers.front().cols()));
    markers.push_back(u.markers.topRows(std::min(aligned, u.markers.rows())));
  }
  return markers;
}

// Each utterance's alignment over its trimmed markers' frames, with their PCA weights.
std::vector<AlignedUtterance> projected(const PcaFaceBasis& pca, const std::vector<AlignedFaceUtterance>& utterances,
                                        const std::vector<Eigen::MatrixXd>& markers) {
  std::vector<AlignedUtterance> aligned;
  aligned.reserve(utterances.size());
  for (std::size_t u = 0; u < utterances.size(); ++u) {
    const std::size_t n = static_cast<std::size_t>(markers[u].rows());
    aligned.push_back({std::vector<std::string>(utterances[u].phone.begin(), utterances[u].phone.begin() + n),
                       std::vector<int>(utterances[u].state.begin(), utterances[u].state.begin() + n),
                       pca.project_frames(markers[u])});
  }
  return aligned;
}
}  // namespace

FaceModelFile train_face_model(const std::vector<AlignedFaceUtterance>& utterances, const FaceTrainOptions& options) {
  if (utterances.empty()) throw Error("face training: no training utterances");
  const std::vector<Eigen::MatrixXd> markers = trimmed_markers(utterances, options.max_length_mismatch);
  std::vector<int> leading;
  Eigen::Index total = 0;
  for (std::size_t u = 0; u < utterances.size(); ++u) {
    std::vector<std::string> phones(utterances[u].phone.begin(), utterances[u].phone.begin() + markers[u].rows());
    leading.push_back(std::max(0, leading_silence_frames(phones, options.mapping.silence_phones) -
                                      options.base_skip_tail_frames));
    total += markers[u].rows();
  }

  const Eigen::VectorXd base = options.base ? *options.base : closed_mouth_base(markers, leading);
  Eigen::MatrixXd all(total, markers.front().cols());
  Eigen::Index row = 0;
  for (const Eigen::MatrixXd& m : markers) {
    all.middleRows(row, m.rows()) = m;
    row += m.rows();
  }

  FaceModelFile out;
  out.pca = fit_pca(all, base, options.pca);
  if (!options.marker_names.empty()) {
    if (static_cast<Eigen::Index>(options.marker_names.size()) * 3 != all.cols())
      throw Error("face training: " + std::to_string(options.marker_names.size()) + " marker names for " +
                  std::to_string(all.cols() / 3) + " markers");
    out.pca.marker_names = options.marker_names;
  }

  const std::vector<AlignedUtterance> aligned = projected(out.pca, utterances, markers);
  std::optional<GenerationTrainingOptions> generation = options.generation;
  if (options.selection) {
    out.selection = select_method(out.pca, aligned, markers, options.mapping, *options.selection);
    if (generation && out.selection.ridge > 0) generation->ridge = out.selection.ridge;
  }
  out.tables = train_mapping(aligned, options.mapping);
  out.tables.shrinkage = out.selection.shrinkage;
  out.tables.method_shrinkage = out.selection.method_shrinkage;
  if (generation)
    for (BackoffLevel level : {BackoffLevel::v, BackoffLevel::sv, BackoffLevel::psv})
      train_generation_means(out.tables, level, aligned, *generation);
  if (options.closure)
    out.closure = choose_lip_closure(out.pca, aligned, markers, options.mapping, default_method(out),
                                     generation.value_or(GenerationTrainingOptions{}), *options.closure);
  out.pca_subsample = options.pca.subsample;
  out.training_utterances = static_cast<int>(utterances.size());
  out.training_frames = static_cast<long>(total);
  return out;
}

LipClosure lip_closure_for(const FaceModelFile& model, const std::vector<AlignedFaceUtterance>& utterances,
                           const ClosureSelection& options, int max_length_mismatch) {
  if (utterances.empty()) throw Error("lip closure: no training utterances");
  const std::vector<Eigen::MatrixXd> markers = trimmed_markers(utterances, max_length_mismatch);
  if (markers.front().cols() != model.pca.frame_size())
    throw Error("lip closure: the utterances have " + std::to_string(markers.front().cols()) +
                " marker values per frame, the face model " + std::to_string(model.pca.frame_size()));
  MappingOptions mapping;
  mapping.silence_phones = model.tables.silence_phones;
  mapping.silence = model.tables.silence;
  mapping.viseme_rule = model.tables.visemes.rule;
  mapping.min_count = model.tables.min_count;
  GenerationTrainingOptions generation;
  if (model.selection.ridge > 0) generation.ridge = model.selection.ridge;
  return choose_lip_closure(model.pca, projected(model.pca, utterances, markers), markers, mapping,
                            default_method(model), generation, options);
}

}  // namespace speechface::face
