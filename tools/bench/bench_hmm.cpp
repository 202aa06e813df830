// Phone HMMs on real speech: train on a fixed split of ../shared/data/ljspeech, recognise
// the held-out clips, score them HResults-style; report %Acc, decoding real-time factor
// on one core, training time and peak memory (docs/benchmarks.md).
//
// Split (fixed, documented): utterance names sorted; the first 100 train, the last 13 test.
// A plain program (one training run is the measurement): accepts Google Benchmark's
// --benchmark_out=FILE so `make bench` can collect its JSON like the others.
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "hmm/labels.h"
#include "hmm/phone_model.h"
#include "hmm/score.h"
#include "hmm/training_data.h"
#include "pipeline/corpus_speech.h"
#include "pipeline/uncertain_recognition.h"

namespace {
namespace fs = std::filesystem;
using namespace speechface;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

hmm::UtteranceFiles slice(const hmm::UtteranceFiles& all, std::size_t begin, std::size_t end) {
  hmm::UtteranceFiles out = all;
  out.names.assign(all.names.begin() + static_cast<long>(begin), all.names.begin() + static_cast<long>(end));
  out.wavs.assign(all.wavs.begin() + static_cast<long>(begin), all.wavs.begin() + static_cast<long>(end));
  out.labels.assign(all.labels.begin() + static_cast<long>(begin), all.labels.begin() + static_cast<long>(end));
  return out;
}

std::string arg_value(int argc, char** argv, const std::string& key, const std::string& fallback) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind(key + "=", 0) == 0) return a.substr(key.size() + 1);
  }
  return fallback;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const char* shared = std::getenv("SPEECHFACE_SHARED");
    const fs::path data_dir = arg_value(argc, argv, "--data", shared ? std::string(shared) + "/data/ljspeech" : "../shared/data/ljspeech");
    const std::size_t train_count = std::stoul(arg_value(argc, argv, "--train", "100"));
    const std::size_t test_count = std::stoul(arg_value(argc, argv, "--test", "13"));
    hmm::RecipeOptions recipe;
    const hmm::TrainingOptions defaults;
    recipe.training.mixtures = std::stoi(arg_value(argc, argv, "--mixtures", std::to_string(defaults.mixtures)));
    recipe.training.iterations = std::stoi(arg_value(argc, argv, "--iterations", "6"));
    recipe.training.variance_floor_fraction = std::stod(arg_value(argc, argv, "--floor", "0.01"));
    recipe.heldout_fraction = std::stod(arg_value(argc, argv, "--heldout", "0.1"));
    recipe.retrain_on_all = arg_value(argc, argv, "--retrain", "0") == "1";
    recipe.training.realign = arg_value(argc, argv, "--realign", "1") == "1";
    recipe.training.min_frames_per_component = std::stod(arg_value(argc, argv, "--min-frames", std::to_string(defaults.min_frames_per_component)));
    const std::string out_json = arg_value(argc, argv, "--benchmark_out", "");
    const fs::path hyp_dir = arg_value(argc, argv, "--hyp-out", "");
    if (!fs::is_directory(data_dir)) {
      std::fprintf(stderr, "bench_hmm: %s is missing: skipped\n", data_dir.c_str());
      return 0;
    }
    const hmm::UtteranceFiles all = pipeline::find_speech(data_dir);
    if (all.names.size() < train_count + test_count) {
      std::fprintf(stderr, "bench_hmm: %s has %zu clips, need %zu\n", data_dir.c_str(), all.names.size(),
                   train_count + test_count);
      return 1;
    }
    auto t0 = Clock::now();
    const auto train = hmm::load_utterances(slice(all, 0, train_count));
    const auto test = hmm::load_utterances(slice(all, all.names.size() - test_count, all.names.size()));
    const double feature_seconds = seconds_since(t0);
    long train_frames = 0;
    for (const auto& u : train) train_frames += u.features.rows();

    recipe.training.progress = [](const hmm::IterationReport& r) {
      std::fprintf(stderr, "  %s %d mix %d/%d: LL/frame %.3f (%.2f s)\n", r.stage.c_str(), r.mixtures, r.iteration,
                   r.iterations, r.log_likelihood_per_frame, r.seconds);
    };
    recipe.log = [](const std::string& l) { std::fprintf(stderr, "  %s\n", l.c_str()); };
    t0 = Clock::now();
    const hmm::PhoneModel model = hmm::train_phone_model(train, recipe);
    const double train_seconds = seconds_since(t0);

    // Decoding on one core, one utterance after the other.
    hmm::ScoreResult score;
    double decode_seconds = 0.0, audio_seconds = 0.0, posterior_seconds = 0.0;
    for (const auto& u : test) {
      t0 = Clock::now();
      const hmm::DecodedPath path = hmm::recognize_path(model.hmms, model.bigram, u.features, model.decode);
      decode_seconds += seconds_since(t0);
      audio_seconds += static_cast<double>(u.features.rows()) * 0.01;
      // What `animate` adds without a script: the posteriors of the same loop.
      t0 = Clock::now();
      hmm::loop_posteriors(model.hmms, model.bigram, u.features, model.decode, pipeline::kDefaultPosteriorScale);
      posterior_seconds += seconds_since(t0);
      std::vector<hmm::Label> hyp, ref;
      for (const auto& p : path.phones) hyp.push_back({.name = model.hmms.model_name(p.model)});
      for (const auto& p : u.phones) ref.push_back({.name = p});
      score += hmm::score_sequences(hmm::normalise_for_scoring(ref), hmm::normalise_for_scoring(hyp));
      if (!hyp_dir.empty()) hmm::write_htk_lab(hyp_dir / (u.name + ".lab"), hyp);
    }
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    const double peak_mib = static_cast<double>(usage.ru_maxrss) / 1024.0;

    std::printf("bench_hmm: ljspeech, first %zu sorted clips train (%.1f min), last %zu test (%.1f s)\n", train_count,
                static_cast<double>(train_frames) / 6000.0, test_count, audio_seconds);
    std::printf("  models %d, mixtures %d, iterations/stage %d, LM scale %.1f, insertion penalty %.1f\n",
                model.hmms.model_count(), recipe.training.mixtures, recipe.training.iterations, model.decode.lm_scale,
                model.decode.insertion_penalty);
    std::printf("  PHONE: %%Corr=%.2f, Acc=%.2f [H=%d, D=%d, S=%d, I=%d, N=%d]\n", score.percent_correct(),
                score.accuracy(), score.correct, score.deletions, score.substitutions, score.insertions, score.n);
    std::printf("  training %.1f s (features %.1f s for %zu clips), decoding RTF %.4f, posteriors RTF %.4f (one core), "
                "peak RSS %.0f MiB\n",
                train_seconds, feature_seconds, train.size() + test.size(), decode_seconds / audio_seconds,
                posterior_seconds / audio_seconds, peak_mib);
    if (!out_json.empty()) {
      const nlohmann::json j = {{"benchmark", "bench_hmm"},
                                {"train_clips", train_count},
                                {"test_clips", test_count},
                                {"mixtures", recipe.training.mixtures},
                                {"iterations", recipe.training.iterations},
                                {"lm_scale", model.decode.lm_scale},
                                {"insertion_penalty", model.decode.insertion_penalty},
                                {"percent_correct", score.percent_correct()},
                                {"accuracy", score.accuracy()},
                                {"n", score.n},
                                {"substitutions", score.substitutions},
                                {"deletions", score.deletions},
                                {"insertions", score.insertions},
                                {"training_seconds", train_seconds},
                                {"feature_seconds", feature_seconds},
                                {"decode_rtf", decode_seconds / audio_seconds},
                                {"posterior_rtf", posterior_seconds / audio_seconds},
                                {"peak_rss_mib", peak_mib}};
      fs::create_directories(fs::path(out_json).parent_path().empty() ? "." : fs::path(out_json).parent_path());
      std::ofstream(out_json) << j.dump(2) << "\n";
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_hmm: error: %s\n", e.what());
    return 1;
  }
}
