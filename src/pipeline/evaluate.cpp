#include "pipeline/evaluate.h"

#include <mutex>
#include <optional>

#include "core/error.h"
#include "core/parallel.h"
#include "core/phones.h"
#include "pipeline/alignment.h"
#include "pipeline/animate.h"
#include "pipeline/corpus_speech.h"

namespace speechface::pipeline {

EvaluatedList evaluate_list(const SpeechFaceModel& model, const corpus::Corpus& corpus, const std::string& list,
                            const EvaluateOptions& options) {
  const std::vector<std::string>& names = list == "test" ? corpus.test : corpus.train;
  EvaluatedList out;
  if (names.empty()) return out;
  const std::vector<hmm::TrainingUtterance> data = load_speech(corpus, names, options.threads);
  out.decoded.resize(data.size());
  std::vector<std::optional<face::EvalUtterance>> forced(data.size());
  std::vector<hmm::ScoreResult> scores(data.size());
  std::vector<std::string> ignore = corpus.silence_phones;
  ignore.insert(ignore.end(), silence_spellings().begin(), silence_spellings().end());
  const hmm::HmmSet& set = model.phones.hmms;
  std::mutex mutex;
  std::size_t done = 0;
  parallel_for(data.size(), options.threads, [&](std::size_t i) {
    const hmm::TrainingUtterance& u = data[i];
    const Eigen::MatrixXd markers = face_markers_on_feature_frames(corpus, u.name, u.features.rows());
    hmm::DecodedPath decoded;
    try {
      decoded = hmm::recognize_path(set, model.phones.bigram, u.features, model.phones.decode);
    } catch (const Error& e) {
      throw Error(u.name + ": " + e.what());
    }
    StatePath recognised = to_state_path(set, decoded.frames);
    out.decoded[i] = {u.name, markers, std::move(recognised.phone), std::move(recognised.state)};
    // The forced alignment needs a model of every labelled phone; an open-set word may hold
    // a phone the training words never had. Such an utterance still counts in the decoded
    // (the paper's) E, and is left out of the forced E with a note.
    try {
      StatePath aligned = force_align(model.phones, u);
      forced[i] = face::EvalUtterance{u.name, markers, std::move(aligned.phone), std::move(aligned.state)};
    } catch (const Error& e) {
      const std::lock_guard<std::mutex> lock(mutex);
      if (options.note) options.note(u.name + " left out of the forced-alignment E: " + e.what());
    }
    std::vector<hmm::Label> ref, hyp;
    for (const std::string& p : u.phones) ref.push_back({-1, -1, p, -1});
    for (const hmm::PhoneSegment& p : decoded.phones) hyp.push_back({-1, -1, set.model_name(p.model), -1});
    scores[i] = hmm::score_sequences(hmm::normalise_for_scoring(ref, ignore), hmm::normalise_for_scoring(hyp, ignore));
    const std::lock_guard<std::mutex> lock(mutex);
    if (options.progress) options.progress(list, ++done, data.size());
  });
  out.names = names;
  for (std::optional<face::EvalUtterance>& f : forced)
    if (f) out.forced.push_back(std::move(*f));
  for (const hmm::ScoreResult& s : scores) out.score += s;
  return out;
}

Evaluation evaluate(const SpeechFaceModel& model, const corpus::Corpus& corpus, const EvaluateOptions& options) {
  Evaluation out;
  out.closed = evaluate_list(model, corpus, "train", options);
  if (!corpus.test.empty()) out.open = evaluate_list(model, corpus, "test", options);
  const std::vector<face::Method> methods = face::all_methods();
  const face::PcaFaceBasis& pca = model.face.pca;
  const face::MappingTables& tables = model.face.tables;
  face::TableResult& table = out.table;
  table.closed = face::evaluate_set(pca, tables, out.closed.decoded, methods, &model.face.closure);
  if (!out.closed.forced.empty()) table.closed_forced = face::evaluate_set(pca, tables, out.closed.forced, methods, &model.face.closure);
  if (!out.open.decoded.empty()) table.open = face::evaluate_set(pca, tables, out.open.decoded, methods, &model.face.closure);
  if (!out.open.forced.empty()) table.open_forced = face::evaluate_set(pca, tables, out.open.forced, methods, &model.face.closure);
  table.closure_closed = face::evaluate_lip_closure(pca, tables, out.closed.decoded, methods, {}, &model.face.closure);
  if (!out.open.decoded.empty()) table.closure_open = face::evaluate_lip_closure(pca, tables, out.open.decoded, methods, {}, &model.face.closure);
  table.components = pca.num_components();
  table.contribution = pca.contribution;
  // The paper's recogniser is judged on unseen speech: the open set when there is one.
  const hmm::ScoreResult& score = out.open.score.n > 0 ? out.open.score : out.closed.score;
  if (score.n > 0) table.phone_accuracy = score.accuracy();
  table.default_method = face::to_string(resolve_method(model.face, ""));
  table.selection = model.face.selection;
  return out;
}

const face::EvalUtterance* find_decoded(const Evaluation& evaluation, const std::string& name) {
  for (const EvaluatedList* list : {&evaluation.open, &evaluation.closed})
    for (const face::EvalUtterance& u : list->decoded)
      if (u.name == name) return &u;
  return nullptr;
}

}  // namespace speechface::pipeline
