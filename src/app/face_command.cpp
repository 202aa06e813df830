// `speechface face train | eval`: the face half of the method (METHOD.md parts 4, 6, 7) run
// on a corpus folder, joined to the phone HMMs. train: forced alignment of every training
// utterance + its markers on the 100 Hz feature frames -> PCA, visemes, V / SV / PSV tables,
// written with the HMM files into one model folder. eval: the paper's Table 1, decoding the
// audio with content unknown, and the same with the forced alignment.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "app/face_pipeline.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/progress.h"
#include "face/evaluation.h"
#include "face/synthesis.h"
#include "face/training.h"
#include "hmm/labels.h"
#include "hmm/score.h"
#include "hmm/training_data.h"

namespace speechface::app {
namespace fs = std::filesystem;

namespace {

struct FaceTrainArgs {
  fs::path corpus, hmm, out;
  int components = 5;
  double min_contribution = 0;
  int min_count = 1;
  double mge_ridge = face::GenerationTrainingOptions{}.ridge;
  int threads = 0;
};

struct FaceEvalArgs {
  fs::path model, corpus;
  std::string format = "json";
  std::string plot_utterance;
  fs::path plot_out;
  int threads = 0;
};

std::string read_whole_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": cannot read");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

bool has_gap(const Eigen::MatrixXd& m) { return !m.allFinite(); }

// Forced alignment of one utterance, its error naming the utterance.
StatePath align(const hmm::PhoneModel& phones, const hmm::TrainingUtterance& u) {
  try {
    return to_state_path(phones.hmms, hmm::force_align(phones.hmms, u.features, u.phones));
  } catch (const Error& e) {
    throw Error(u.name + ": " + e.what());
  }
}

void train(const FaceTrainArgs& a) {
  const corpus::Corpus corpus = corpus::load_corpus(a.corpus);
  const hmm::PhoneModel phones = hmm::load_phone_model(a.hmm);
  const hmm::DataFolder folder = hmm::find_data(a.corpus, "train");
  std::fprintf(stderr, "face train: reading %zu training utterances of %s\n", folder.names.size(), a.corpus.c_str());
  const std::vector<hmm::TrainingUtterance> data = hmm::load_utterances(folder, a.threads);

  std::vector<face::TrainingUtterance> utterances(data.size());
  Progress progress("face train: align + markers", data.size(), "utterances");
  std::mutex progress_mutex;
  parallel_for(data.size(), a.threads, [&](std::size_t i) {
    const hmm::TrainingUtterance& u = data[i];
    StatePath path = align(phones, u);
    Eigen::MatrixXd markers = face_markers_on_feature_frames(corpus, u.name, u.features.rows());
    if (has_gap(markers))
      throw Error(corpus.markers(u.name).string() + ": gaps longer than 0.1 s remain after filling; " +
                  "the face model needs complete training markers (fill them or leave " + u.name + " out of train.list)");
    utterances[i] = {u.name, std::move(path.phone), std::move(path.state), std::move(markers)};
    const std::lock_guard<std::mutex> lock(progress_mutex);
    progress.advance(1);
  });
  progress.finish();

  if (corpus.base_face != "leading-silence")
    throw Error(a.corpus.string() + "/corpus.toml: base_face '" + corpus.base_face +
                "' is not supported by face train (expected \"leading-silence\")");
  face::FaceTrainOptions options;
  options.pca.components = a.components;
  options.pca.min_contribution = a.min_contribution;
  options.mapping.silence_phones = corpus.silence_phones;
  options.mapping.min_count = a.min_count;
  options.generation->ridge = a.mge_ridge;
  options.marker_names = corpus.face_markers;
  const face::FaceModelFile model = face::train_face_model(utterances, options);

  // One folder holds everything synthesis needs: face.json and the recogniser's files.
  write_face_model(a.out, model);
  for (const fs::directory_entry& entry : fs::directory_iterator(a.hmm)) {
    if (!entry.is_regular_file() || entry.path().filename() == face::kFaceFileName) continue;
    if (entry.path().filename().string().front() == '.') continue;  // temporaries of atomic writes
    write_file_atomic(a.out / entry.path().filename(), read_whole_file(entry.path()));
  }
  std::printf("%s: %d components (contribution", a.out.c_str(), model.pca.num_components());
  for (double c : model.pca.contribution) std::printf(" %.3f", c);
  std::printf("), %d utterances, %ld frames, %zu V / %zu SV / %zu PSV contexts\n", model.training_utterances,
              model.training_frames, model.tables.v.size(), model.tables.sv.size(), model.tables.psv.size());
}

// One corpus list, decoded from the audio and forced-aligned.
struct EvaluatedList {
  std::vector<std::string> names;
  std::vector<face::EvalUtterance> decoded, forced;
  hmm::ScoreResult score;
};

EvaluatedList evaluate_list(const SpeechFaceModel& model, const corpus::Corpus& corpus, const fs::path& dir,
                            const std::string& list, int threads) {
  const hmm::DataFolder folder = hmm::find_data(dir, list);
  EvaluatedList out;
  if (folder.names.empty()) return out;
  const std::vector<hmm::TrainingUtterance> data = hmm::load_utterances(folder, threads);
  out.decoded.resize(data.size());
  std::vector<std::optional<face::EvalUtterance>> forced(data.size());
  std::vector<hmm::ScoreResult> scores(data.size());
  std::vector<std::string> ignore = corpus.silence_phones;
  for (const char* s : {"sil", "sp", "silB", "silE", "SIL", "spn"}) ignore.emplace_back(s);
  const hmm::HmmSet& set = model.phones.hmms;
  Progress progress("face eval: " + list, data.size(), "utterances");
  std::mutex progress_mutex;
  parallel_for(data.size(), threads, [&](std::size_t i) {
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
      StatePath aligned = align(model.phones, u);
      forced[i] = face::EvalUtterance{u.name, markers, std::move(aligned.phone), std::move(aligned.state)};
    } catch (const Error& e) {
      const std::lock_guard<std::mutex> lock(progress_mutex);
      std::fprintf(stderr, "face eval: %s left out of the forced-alignment E: %s\n", u.name.c_str(), e.what());
    }
    std::vector<hmm::Label> ref, hyp;
    for (const std::string& p : u.phones) ref.push_back({-1, -1, p, -1});
    for (const hmm::PhoneSegment& p : decoded.phones) hyp.push_back({-1, -1, set.model_name(p.model), -1});
    scores[i] = hmm::score_sequences(hmm::normalise_for_scoring(ref, ignore), hmm::normalise_for_scoring(hyp, ignore));
    const std::lock_guard<std::mutex> lock(progress_mutex);
    progress.advance(1);
  });
  progress.finish();
  out.names = folder.names;
  for (std::optional<face::EvalUtterance>& f : forced)
    if (f) out.forced.push_back(std::move(*f));
  for (const hmm::ScoreResult& s : scores) out.score += s;
  return out;
}

// PCA1-3 over time of one utterance: the recording (projected markers) against V, PSV and
// ours (psv-mlpg, v-mge) from the decoded path, like the paper's figures 7 and 8; drawn by gnuplot.
void plot(const SpeechFaceModel& model, const face::EvalUtterance& u, const fs::path& png) {
  const face::FaceModel& pca = model.face.pca;
  if (pca.num_components() < 3) throw Error("--plot needs a model with at least 3 components");
  const Eigen::MatrixXd recording = pca.project_frames(u.markers);
  struct Curve {
    face::Method method;
    const char* colour;
    bool bold;  // ours
  };
  const std::vector<Curve> methods{{face::Method::v, "#1f77b4", false},
                                   {face::Method::psv, "#d62728", false},
                                   {face::Method::psv_mlpg, "#2ca02c", true},
                                   {face::Method::v_mge, "#ff7f0e", true}};
  std::vector<Eigen::MatrixXd> curves;
  for (const Curve& c : methods) curves.push_back(face::synthesize(model.face.tables, u.phone, u.state, c.method));

  const fs::path dir = fs::absolute(png).parent_path();
  fs::create_directories(dir);
  const fs::path data_file = dir / ("." + png.filename().string() + ".dat");
  const fs::path script_file = dir / ("." + png.filename().string() + ".gp");
  const fs::path partial = dir / ("." + png.filename().string() + ".partial.png");
  std::ostringstream dat;
  for (Eigen::Index t = 0; t < recording.rows(); ++t) {
    dat << static_cast<double>(t) / model.face.frame_rate;
    for (int q = 0; q < 3; ++q) {
      dat << ' ' << recording(t, q);
      for (const Eigen::MatrixXd& c : curves) dat << ' ' << (t < c.rows() ? c(t, q) : NAN);
    }
    dat << '\n';
  }
  write_file_atomic(data_file, dat.str());
  std::ostringstream gp;
  gp << "set terminal pngcairo noenhanced size 1000,900 font ',10'\n"
     << "set output '" << partial.string() << "'\n"
     << "set multiplot layout 3,1 title 'utterance " << u.name << ": face parameters over time (decoded from the audio)'\n"
     << "set grid\nset key outside right\n";
  for (int q = 0; q < 3; ++q) {
    // Columns: time, then per component the recording and every method.
    const int base = 2 + q * static_cast<int>(1 + methods.size());
    gp << "set ylabel 'PCA" << q + 1 << "'\n" << (q == 2 ? "set xlabel 'time (s)'\n" : "unset xlabel\n")
       << "plot '" << data_file.string() << "' using 1:" << base << " with lines lw 2 lc rgb 'black' title 'recording'";
    for (std::size_t m = 0; m < methods.size(); ++m)
      gp << ", '' using 1:" << base + 1 + static_cast<int>(m) << " with lines" << (methods[m].bold ? " lw 2" : "")
         << " lc rgb '" << methods[m].colour << "' title '" << face::to_string(methods[m].method) << "'";
    gp << "\n";
  }
  gp << "unset multiplot\nset output\n";
  write_file_atomic(script_file, gp.str());
  const std::string command = "gnuplot '" + script_file.string() + "'";
  const int rc = std::system(command.c_str());
  fs::remove(data_file);
  fs::remove(script_file);
  if (rc != 0) {
    fs::remove(partial);
    throw Error("--plot: gnuplot failed (exit status " + std::to_string(rc) +
                "); is it installed? (tools/install-deps.sh installs gnuplot-nox)");
  }
  fs::rename(partial, png);
  std::fprintf(stderr, "face eval: plot of %s written to %s\n", u.name.c_str(), png.c_str());
}

void eval(const FaceEvalArgs& a) {
  if (!a.plot_utterance.empty() && a.plot_out.empty()) throw Error("--plot needs --plot-out FILE.png");
  const SpeechFaceModel model = load_speechface_model(a.model);
  const corpus::Corpus corpus = corpus::load_corpus(a.corpus);
  const EvaluatedList closed = evaluate_list(model, corpus, a.corpus, "train", a.threads);
  const EvaluatedList open = corpus.test.empty() ? EvaluatedList{} : evaluate_list(model, corpus, a.corpus, "test", a.threads);

  const std::vector<face::Method> methods = face::all_methods();
  const face::FaceModel& pca = model.face.pca;
  const face::MappingTables& tables = model.face.tables;
  face::TableResult table;
  table.closed = face::evaluate_set(pca, tables, closed.decoded, methods);
  if (!closed.forced.empty()) table.closed_forced = face::evaluate_set(pca, tables, closed.forced, methods);
  if (!open.decoded.empty()) table.open = face::evaluate_set(pca, tables, open.decoded, methods);
  if (!open.forced.empty()) table.open_forced = face::evaluate_set(pca, tables, open.forced, methods);
  table.closure_closed = face::evaluate_lip_closure(pca, tables, closed.decoded, methods);
  if (!open.decoded.empty()) table.closure_open = face::evaluate_lip_closure(pca, tables, open.decoded, methods);
  table.components = pca.num_components();
  table.contribution = pca.contribution;
  // The paper's recogniser is judged on unseen speech: the open set when there is one.
  const hmm::ScoreResult& score = open.score.n > 0 ? open.score : closed.score;
  if (score.n > 0) table.phone_accuracy = score.accuracy();
  std::fprintf(stderr, "face eval: phone accuracy %%Acc closed %.1f %%, open %.1f %%\n", closed.score.accuracy(),
               open.score.n > 0 ? open.score.accuracy() : NAN);

  if (!a.plot_utterance.empty()) {
    const face::EvalUtterance* found = nullptr;
    for (const EvaluatedList* l : {&open, &closed})
      for (const face::EvalUtterance& u : l->decoded)
        if (!found && u.name == a.plot_utterance) found = &u;
    if (!found) throw Error("--plot: no utterance '" + a.plot_utterance + "' in train.list or test.list of " + a.corpus.string());
    plot(model, *found, a.plot_out);
  }
  if (a.format == "md")
    std::printf("%s", table.to_markdown().c_str());
  else
    std::printf("%s\n", table.to_json().dump(1).c_str());
}

}  // namespace

void add_face_command(CLI::App& root) {
  CLI::App* face_cmd = root.add_subcommand("face", "Face model: train from a corpus, evaluate (the paper's Table 1)");
  face_cmd->require_subcommand(1);

  auto t = std::make_shared<FaceTrainArgs>();
  CLI::App* train_cmd = face_cmd->add_subcommand("train", "Train the face model; MODEL gets face.json and the HMM files");
  train_cmd->add_option("--corpus", t->corpus, "Corpus folder (corpus.toml, train.list, wav/, lab/, markers/)")->required();
  train_cmd->add_option("--hmm", t->hmm, "Phone model folder from `speechface hmm train`")->required();
  train_cmd->add_option("--out", t->out, "Model folder to write")->required();
  train_cmd->add_option("--components", t->components, "PCA components K")->check(CLI::Range(1, 1000))->capture_default_str();
  train_cmd->add_option("--min-contribution", t->min_contribution,
                        "Instead of K: the smallest K whose cumulative contribution reaches this (0..1)")
      ->check(CLI::Range(0.0, 1.0));
  train_cmd->add_option("--min-count", t->min_count,
                        "Contexts with fewer training frames back off (PSV -> SV -> V; docs/face-model.md)")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  train_cmd->add_option("--mge-ridge", t->mge_ridge,
                        "Pull of the *-mge means towards the ML means, in frames (docs/face-model.md)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  train_cmd->add_option("--threads", t->threads, "Threads (0: all cores)")->check(CLI::Range(0, 1024));
  train_cmd->callback([t] { train(*t); });

  auto e = std::make_shared<FaceEvalArgs>();
  CLI::App* eval_cmd = face_cmd->add_subcommand("eval", "E (mm) per method on the closed and open sets, decoded from the audio");
  eval_cmd->add_option("--model", e->model, "Model folder from `speechface face train`")->required();
  eval_cmd->add_option("--corpus", e->corpus, "Corpus folder")->required();
  eval_cmd->add_option("--format", e->format, "Output format")->check(CLI::IsMember({"json", "md"}))->capture_default_str();
  eval_cmd->add_option("--plot", e->plot_utterance, "Utterance to plot (PCA1-3 over time: recording, v, psv, psv-mlpg, v-mge)");
  eval_cmd->add_option("--plot-out", e->plot_out, "PNG file for --plot");
  eval_cmd->add_option("--threads", e->threads, "Threads (0: all cores)")->check(CLI::Range(0, 1024));
  eval_cmd->callback([e] { eval(*e); });
}

}  // namespace speechface::app
