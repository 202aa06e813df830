// `speechface face train | eval`: option parsing, progress and printing around the
// pipeline's train_face and evaluate jobs (pipeline/train_face.h, pipeline/evaluate.h).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "app/commands.h"
#include "core/error.h"
#include "core/progress.h"
#include "face/training.h"
#include "pipeline/evaluate.h"
#include "pipeline/model_folder.h"
#include "pipeline/plot.h"
#include "pipeline/train_face.h"

namespace speechface::app {
namespace fs = std::filesystem;

namespace {

// The options bind to the pipeline's own structs, whose defaults are the commands'.
struct FaceTrainArgs {
  fs::path corpus, hmm, out, many_voices;
  pipeline::TrainFaceOptions options = pipeline::default_train_face_options();
};

struct FaceEvalArgs {
  fs::path model, corpus;
  std::string format = "json";
  std::string plot_utterance;
  fs::path plot_out;
  pipeline::EvaluateOptions options;
};

void train(const FaceTrainArgs& a) {
  const corpus::Corpus corpus = corpus::load_corpus(a.corpus);
  const hmm::PhoneModel phones = hmm::load_phone_model(a.hmm);
  std::fprintf(stderr, "face train: reading %zu training utterances of %s\n", corpus.train.size(), a.corpus.c_str());
  pipeline::TrainFaceOptions options = a.options;
  Progress progress("face train: align + markers", corpus.train.size(), "utterances");
  options.progress = [&](std::size_t, std::size_t) { progress.advance(1); };
  const face::FaceModelFile model = pipeline::train_face(corpus, phones, options);
  progress.finish();
  pipeline::save_model(a.out, model, a.hmm, a.many_voices);
  std::printf("%s: %d components (contribution", a.out.c_str(), model.pca.num_components());
  for (double c : model.pca.contribution) std::printf(" %.3f", c);
  std::printf("), %d utterances, %ld frames, %zu V / %zu SV / %zu PSV contexts\n", model.training_utterances,
              model.training_frames, model.tables.v.size(), model.tables.sv.size(), model.tables.psv.size());
  if (!model.selection.method.empty())
    std::printf("%s: default method %s (%d-fold CV E %.3f mm; shrinkage %g, MGE ridge %g frames)\n", a.out.c_str(),
                model.selection.method.c_str(), model.selection.folds, model.selection.error_mm,
                model.selection.shrinkage, model.selection.ridge);
}

struct FaceClosureArgs {
  fs::path model, corpus;
  face::ClosureSelection options;
};

// Adds (or replaces) the lip closure of a model trained before it, learned from the corpus's
// train.list as `face train` would, the rest of face.json untouched.
void closure(const FaceClosureArgs& a) {
  pipeline::SpeechFaceModel model = pipeline::load_model(a.model);
  const corpus::Corpus corpus = corpus::load_corpus(a.corpus);
  Progress progress("face closure: align + markers", corpus.train.size(), "utterances");
  const std::vector<face::AlignedFaceUtterance> utterances = pipeline::align_training_faces(
      corpus, model.phones, a.options.threads, [&](std::size_t, std::size_t) { progress.advance(1); });
  progress.finish();
  model.face.closure = face::lip_closure_for(model.face, utterances, a.options);
  face::write_face_model(a.model, model.face);
  const face::LipClosure& c = model.face.closure;
  for (const face::ClosureCandidate& k : c.candidates)
    std::printf("  %-10s held-out E %.4f mm, lip closure %.3f mm\n",
                k.taper_frames < 0 ? "off" : ("taper " + std::to_string(k.taper_frames)).c_str(), k.error_mm, k.closure_mm);
  if (c.phones.empty()) {
    std::printf("%s: no lip closure (%s)\n", a.model.c_str(),
                c.candidates.empty() ? "no phone closes the lips in the corpus, or no lip markers" : "held-out E is lowest without");
    return;
  }
  std::string phones;
  for (const std::string& p : c.phones) phones += " " + p;
  std::printf("%s: lips close on%s to %.2f mm, faded over %d frames (%d-fold cross-validation)\n", a.model.c_str(),
              phones.c_str(), c.opening_mm, c.taper_frames, c.folds);
}

void eval(const FaceEvalArgs& a) {
  if (!a.plot_utterance.empty() && a.plot_out.empty()) throw Error("--plot needs --plot-out FILE.png");
  const pipeline::SpeechFaceModel model = pipeline::load_model(a.model);
  const corpus::Corpus corpus = corpus::load_corpus(a.corpus);
  pipeline::EvaluateOptions options = a.options;
  StagedProgress progress("face eval", "utterances");
  options.progress = [&](const std::string& list, std::size_t, std::size_t total) { progress.advance(list, total); };
  options.note = [](const std::string& line) { std::fprintf(stderr, "face eval: %s\n", line.c_str()); };
  const pipeline::Evaluation result = pipeline::evaluate(model, corpus, options);
  progress.finish();
  std::fprintf(stderr, "face eval: phone accuracy %%Acc closed %.1f %%, open %.1f %%\n", result.closed.score.accuracy(),
               result.open.score.n > 0 ? result.open.score.accuracy() : NAN);

  if (!a.plot_utterance.empty()) {
    const face::EvalUtterance* found = pipeline::find_decoded(result, a.plot_utterance);
    if (!found) throw Error("--plot: no utterance '" + a.plot_utterance + "' in train.list or test.list of " + a.corpus.string());
    pipeline::plot_utterance(model, *found, a.plot_out);
    std::fprintf(stderr, "face eval: plot of %s written to %s\n", found->name.c_str(), a.plot_out.c_str());
  }
  if (a.format == "md")
    std::printf("%s", result.table.to_markdown().c_str());
  else
    std::printf("%s\n", result.table.to_json().dump(1).c_str());
}

}  // namespace

void add_face_command(CLI::App& root) {
  CLI::App* face_cmd = root.add_subcommand("face", "Face model: train from a corpus, evaluate (the paper's Table 1)");
  face_cmd->require_subcommand(1);

  auto t = std::make_shared<FaceTrainArgs>();
  CLI::App* train_cmd = face_cmd->add_subcommand("train", "Train the face model; MODEL gets face.json and the HMM files");
  train_cmd->add_option("--corpus", t->corpus, "Corpus folder (corpus.toml, train.list, wav/, lab/, markers/)")->required();
  train_cmd->add_option("--hmm", t->hmm, "Phone model folder from `speechface hmm train`")->required();
  train_cmd->add_option("--many-voices", t->many_voices,
                        "Another `hmm train` folder over the same phones (many speakers): MODEL/many-voices/, used for "
                        "the recordings it hears better (docs/model-format.md)");
  train_cmd->add_option("--out", t->out, "Model folder to write")->required();
  face::FaceTrainOptions& f = t->options.face;
  train_cmd->add_option("--components", f.pca.components, "PCA components K")->check(CLI::Range(1, 1000))->capture_default_str();
  train_cmd->add_option("--min-contribution", f.pca.min_contribution,
                        "Instead of K: the smallest K whose cumulative contribution reaches this (0..1)")
      ->check(CLI::Range(0.0, 1.0));
  train_cmd->add_option("--min-count", f.mapping.min_count,
                        "Contexts with fewer training frames back off (PSV -> SV -> V; docs/face-model.md)")
      ->check(CLI::Range(1, 1000000))->capture_default_str();
  train_cmd->add_option("--mge-ridge", f.generation->ridge,
                        "Pull of the *-mge means towards the ML means, in frames (docs/face-model.md)")
      ->check(CLI::PositiveNumber)->capture_default_str();
  train_cmd->add_option("--folds", f.selection->folds,
                        "Cross-validation folds over train.list that choose the default method, shrinkage and MGE "
                        "ridge (< 2: no selection, --mge-ridge kept)")
      ->check(CLI::Range(0, 1000))->capture_default_str();
  add_threads_option(train_cmd, t->options.threads);
  train_cmd->callback([t] { train(*t); });

  auto c = std::make_shared<FaceClosureArgs>();
  CLI::App* closure_cmd = face_cmd->add_subcommand(
      "closure", "Add lip closure on the phones that close the lips to a model trained before it (docs/face-model.md)");
  closure_cmd->add_option("--model", c->model, "Model folder to update (its face.json)")->required();
  closure_cmd->add_option("--corpus", c->corpus, "The corpus it was trained on (train.list only is read)")->required();
  closure_cmd->add_option("--folds", c->options.folds, "Cross-validation folds over train.list that choose the taper")
      ->check(CLI::Range(2, 1000))->capture_default_str();
  add_threads_option(closure_cmd, c->options.threads);
  closure_cmd->callback([c] { closure(*c); });

  auto e = std::make_shared<FaceEvalArgs>();
  CLI::App* eval_cmd = face_cmd->add_subcommand("eval", "E (mm) per method on the closed and open sets, decoded from the audio");
  eval_cmd->add_option("--model", e->model, "Model folder from `speechface face train`")->required();
  eval_cmd->add_option("--corpus", e->corpus, "Corpus folder")->required();
  eval_cmd->add_option("--format", e->format, "Output format")->check(CLI::IsMember({"json", "md"}))->capture_default_str();
  eval_cmd->add_option("--plot", e->plot_utterance, "Utterance to plot (PCA1-3 over time: recording, v, psv, psv-mlpg, v-mge)");
  eval_cmd->add_option("--plot-out", e->plot_out, "PNG file for --plot");
  add_threads_option(eval_cmd, e->options.threads);
  eval_cmd->callback([e] { eval(*e); });
}

}  // namespace speechface::app
