#include "hmm/phone_model.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <sstream>
#include <thread>

#include "core/atomic_file.h"
#include "core/file.h"
#include "core/error.h"
#include "hmm/gmm.h"
#include "hmm/mmf.h"
#include "hmm/score.h"
#include "core/parallel.h"

namespace speechface::hmm {
namespace fs = std::filesystem;

namespace {

std::string read_text(const fs::path& path) {
  return read_file(path, "the phone model file (is this a model folder written by `speechface hmm train`?)");
}

nlohmann::json parse_json(const fs::path& path) {
  try {
    return nlohmann::json::parse(read_text(path));
  } catch (const nlohmann::json::exception& e) {  // syntax, or a number out of a double's range
    fail_in_file(path, std::string("not valid JSON: ") + e.what());
  }
}

std::vector<Label> as_labels(const std::vector<std::string>& names) {
  std::vector<Label> out;
  for (const auto& n : names) out.push_back(Label{.name = n});
  return out;
}

}  // namespace

void save_phone_model(const fs::path& dir, const PhoneModel& model) {
  fs::create_directories(dir);
  write_mmf(dir / "hmmdefs.mmf", model.hmms);
  std::string list;
  for (int m = 0; m < model.hmms.model_count(); ++m) list += model.hmms.model_name(m) + "\n";
  write_file_atomic(dir / "phones.list", list);
  nlohmann::json bigram = model.bigram.to_json(model.hmms);
  bigram["lm_scale"] = model.decode.lm_scale;
  bigram["insertion_penalty"] = model.decode.insertion_penalty;
  bigram["beam"] = model.decode.beam;
  write_file_atomic(dir / "bigram.json", bigram.dump(1) + "\n");
  nlohmann::json info = model.info;
  info["format"] = "speechface-phone-model 1";
  info["silence_model"] = model.hmms.pauses.silence;
  info["short_pause_model"] = model.hmms.pauses.short_pause;
  write_file_atomic(dir / "info.json", info.dump(2) + "\n");
  // A folder rewritten with a model trained without times must not keep another's offsets.
  if (model.boundaries.empty()) fs::remove(dir / kBoundaryOffsetsFile);
  else write_file_atomic(dir / kBoundaryOffsetsFile, model.boundaries.to_json().dump(1) + "\n");
}

PhoneModel load_phone_model(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw Error(dir.string() + ": no such model folder");
  PhoneModel model;
  model.hmms = read_mmf(dir / "hmmdefs.mmf");
  // phones.list is HTK's HMM list: every name must have a definition.
  std::istringstream list(read_text(dir / "phones.list"));
  std::string name;
  int line = 0;
  while (std::getline(list, name)) {
    ++line;
    if (!name.empty() && name.back() == '\r') name.pop_back();
    if (name.empty()) continue;
    if (model.hmms.find(name) < 0)
      throw Error(FileLoc{(dir / "phones.list").string(), line, 1},
                  "\"" + name + "\" has no definition in hmmdefs.mmf");
  }
  const fs::path info_path = dir / "info.json";
  model.info = parse_json(info_path);
  model.hmms.pauses.silence = model.info.value("silence_model", PauseNames{}.silence);
  model.hmms.pauses.short_pause = model.info.value("short_pause_model", PauseNames{}.short_pause);
  const fs::path bigram_path = dir / "bigram.json";
  const nlohmann::json bigram = parse_json(bigram_path);
  model.bigram = PhoneBigram::from_json(bigram, model.hmms, bigram_path.string());
  try {
    model.decode.lm_scale = bigram.value("lm_scale", model.decode.lm_scale);
    model.decode.insertion_penalty = bigram.value("insertion_penalty", model.decode.insertion_penalty);
    model.decode.beam = bigram.value("beam", model.decode.beam);
  } catch (const nlohmann::json::exception& e) {
    fail_in_file(bigram_path, std::string("bad decoder setting: ") + e.what());
  }
  const fs::path boundaries_path = dir / kBoundaryOffsetsFile;
  if (fs::exists(boundaries_path))  // older folders have none: labels keep the frames' times
    model.boundaries = BoundaryOffsets::from_json(parse_json(boundaries_path), boundaries_path.string());
  return model;
}

void check_same_states(const PhoneModel& own, const PhoneModel& other, const fs::path& other_dir) {
  const auto differ = [&](const std::string& why) {
    throw Error(other_dir.string() + ": " + why + " (a many-voices model must have the phones and states of the "
                "folder's own HMMs)");
  };
  if (other.hmms.dimension() != own.hmms.dimension())
    differ(std::to_string(other.hmms.dimension()) + "-dimensional features, not " +
           std::to_string(own.hmms.dimension()));
  if (other.hmms.model_count() != own.hmms.model_count())
    differ(std::to_string(other.hmms.model_count()) + " phone models where the folder's own HMMs have " +
           std::to_string(own.hmms.model_count()));
  for (int m = 0; m < own.hmms.model_count(); ++m) {
    const std::string& name = own.hmms.model_name(m);
    const int o = other.hmms.find(name);
    if (o < 0) differ("no model of \"" + name + "\"");
    if (other.hmms.model(o).emitting_count() != own.hmms.model(m).emitting_count())
      differ("\"" + name + "\" has " + std::to_string(other.hmms.model(o).emitting_count()) + " states, not " +
             std::to_string(own.hmms.model(m).emitting_count()));
  }
  if (other.hmms.pauses.silence != own.hmms.pauses.silence) differ("its silence is \"" + other.hmms.pauses.silence + "\"");
}

std::optional<PhoneModel> load_many_voices(const fs::path& dir, const PhoneModel& own) {
  const fs::path other_dir = dir / kManyVoicesFolder;
  if (!fs::exists(other_dir)) return std::nullopt;
  PhoneModel other = load_phone_model(other_dir);
  check_same_states(own, other, other_dir);
  return other;
}

double heard_log_likelihood(const PhoneModel& model, const Eigen::MatrixXf& features, const DecodedPath* recognised) {
  if (features.rows() == 0) return 0;
  const std::vector<FrameState> path =
      recognised ? recognised->frames : recognize(model.hmms, model.bigram, features, model.decode);
  const GmmScorer scorer(model.hmms.pool_gmms());
  const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> x = features;
  double total = 0;
  for (std::size_t t = 0; t < path.size(); ++t)
    total += scorer.log_likelihood(model.hmms.model(path[t].model).states.at(static_cast<std::size_t>(path[t].state)),
                                   x.row(static_cast<Eigen::Index>(t)).data());
  return total / static_cast<double>(path.size());
}

Hearing hear(const PhoneModel& own, const std::optional<PhoneModel>& other, const Eigen::MatrixXf& features) {
  Hearing h{&own, std::nullopt, std::nullopt};
  if (!other || features.rows() == 0) return h;
  DecodedPath by_own = recognize_path(own.hmms, own.bigram, features, own.decode);
  DecodedPath by_other = recognize_path(other->hmms, other->bigram, features, other->decode);
  const bool other_hears = heard_log_likelihood(*other, features, &by_other) > heard_log_likelihood(own, features, &by_own);
  h.model = other_hears ? &*other : &own;
  h.heard = other_hears ? std::move(by_other) : by_own;
  h.own = std::move(by_own);
  return h;
}

const PhoneModel& hearing_model(const PhoneModel& own, const std::optional<PhoneModel>& other,
                                const Eigen::MatrixXf& features) {
  return *hear(own, other, features).model;
}

std::vector<std::vector<int>> aligned_model_sequences(const HmmSet& set, const std::vector<TrainingUtterance>& data,
                                                      int threads) {
  std::vector<std::vector<int>> out(data.size());
  parallel_for(data.size(), threads, [&](std::size_t i) {
    for (const PhoneSegment& s : force_align_path(set, data[i].features, data[i].phones).phones) out[i].push_back(s.model);
  });
  return out;
}

double phone_accuracy(const HmmSet& set, const PhoneBigram& bigram, const std::vector<TrainingUtterance>& data,
                      const DecodeOptions& options, int threads) {
  std::vector<ScoreResult> scores(data.size());
  parallel_for(data.size(), threads, [&](std::size_t i) {
    std::vector<std::string> hyp;
    for (const PhoneSegment& s : recognize_path(set, bigram, data[i].features, options).phones)
      hyp.push_back(set.model_name(s.model));
    scores[i] = score_sequences(normalise_for_scoring(as_labels(data[i].phones)), normalise_for_scoring(as_labels(hyp)));
  });
  ScoreResult total;
  for (const ScoreResult& s : scores) total += s;
  return total.accuracy();
}

namespace {
// Every k-th utterance is held out to tune the decoder, when there are enough to spare.
bool held_out(std::size_t i, std::size_t count, const RecipeOptions& options) {
  const int k = options.heldout_fraction > 0.0 ? static_cast<int>(std::lround(1.0 / options.heldout_fraction)) : 0;
  return k > 1 && count >= 10 && i % static_cast<std::size_t>(k) == static_cast<std::size_t>(k - 1);
}
}  // namespace

int recipe_steps(const std::vector<TrainingUtterance>& data, const RecipeOptions& options) {
  std::vector<TrainingUtterance> train;
  bool any_held_out = false;
  for (std::size_t i = 0; i < data.size(); ++i) {
    if (held_out(i, data.size(), options)) any_held_out = true;
    else train.push_back(data[i]);
  }
  int steps = training_steps(train, options.training);
  if (any_held_out) steps += options.retrain_on_all ? training_steps(data, options.training) : options.final_iterations;
  return steps;
}

PhoneModel train_phone_model(const std::vector<TrainingUtterance>& data, const RecipeOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  auto log = [&](const std::string& line) {
    if (options.log) options.log(line);
  };
  // Hold out every k-th utterance when there are enough to spare.
  std::vector<TrainingUtterance> train, heldout;
  for (std::size_t i = 0; i < data.size(); ++i) (held_out(i, data.size(), options) ? heldout : train).push_back(data[i]);

  PhoneModel model;
  nlohmann::json iterations = nlohmann::json::array();
  TrainingOptions topt = options.training;
  topt.progress = [&](const IterationReport& r) {
    iterations.push_back({{"mixtures", r.mixtures}, {"iteration", r.iteration},
                          {"log_likelihood_per_frame", r.log_likelihood_per_frame}, {"seconds", r.seconds}});
    if (options.training.progress) options.training.progress(r);
  };
  model.hmms = train_hmms(train, topt);
  model.bigram = PhoneBigram::train(aligned_model_sequences(model.hmms, train, topt.threads), model.hmms.model_count());

  nlohmann::json grid = nlohmann::json::array();
  if (!heldout.empty()) {
    double best = -1e300;
    for (double scale : options.lm_scales)
      for (double penalty : options.insertion_penalties) {
        DecodeOptions d = model.decode;
        d.lm_scale = scale;
        d.insertion_penalty = penalty;
        const double acc = phone_accuracy(model.hmms, model.bigram, heldout, d, topt.threads);
        grid.push_back({{"lm_scale", scale}, {"insertion_penalty", penalty}, {"accuracy", acc}});
        if (acc > best) best = acc, model.decode = d;
      }
    char line[160];
    std::snprintf(line, sizeof line, "tuned on %zu held-out utterances: LM scale %.1f, insertion penalty %.1f, %%Acc %.2f",
                  heldout.size(), model.decode.lm_scale, model.decode.insertion_penalty, best);
    log(line);
    if (options.on_heldout) options.on_heldout(model, heldout);
    // The held-out utterances join the rest for the last passes.
    if (options.retrain_on_all) model.hmms = train_hmms(data, topt);
    for (int it = 1; it <= (options.retrain_on_all ? 0 : options.final_iterations); ++it) {
      const auto ti = std::chrono::steady_clock::now();
      const ReestimationResult r = baum_welch_iteration(model.hmms, data, topt.threads, topt.segment_tolerance);
      IterationReport rep;
      rep.stage = "all data";
      rep.mixtures = options.training.mixtures;
      rep.iteration = it;
      rep.iterations = options.final_iterations;
      rep.log_likelihood_per_frame = r.log_likelihood / static_cast<double>(std::max(1L, r.frames));
      rep.frames = r.frames;
      rep.utterances = r.utterances;
      rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - ti).count();
      topt.progress(rep);
    }
    model.bigram = PhoneBigram::train(aligned_model_sequences(model.hmms, data, topt.threads), model.hmms.model_count());
  }
  // Boundary offsets from the utterances with times, aligned by the final model.
  const std::vector<BoundaryError> starts = boundary_errors(model.hmms, data, topt.threads);
  model.boundaries = fit_boundary_offsets(starts);
  nlohmann::json boundaries = nullptr;
  if (!starts.empty()) {
    const BoundaryFitReport report = report_fit(starts, model.boundaries);
    boundaries = report.to_json();
    log("boundary " + report.summary());
  }
  long frames = 0;
  for (const auto& u : data) frames += u.features.rows();
  model.info = {{"utterances", data.size()},
                {"frames", frames},
                {"heldout_utterances", heldout.size()},
                {"mixtures", options.training.mixtures},
                {"min_frames_per_component", options.training.min_frames_per_component},
                {"iterations_per_stage", options.training.iterations},
                {"variance_floor_fraction", options.training.variance_floor_fraction},
                {"segment_tolerance_frames", options.training.segment_tolerance},
                {"training_seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()},
                {"iterations", iterations},
                {"tuning", grid},
                {"boundary_offsets", boundaries}};
  return model;
}

}  // namespace speechface::hmm
