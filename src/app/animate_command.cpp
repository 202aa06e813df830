// `speechface animate WAV --model MODEL --out ANIM`: speech in, face parameters out. The
// audio is decoded with content unknown (phone loop + bigram), every 100 Hz frame looks its
// (phone, state, context) up in the model's tables, and the 100 Hz track is resampled to the
// video rate without aliasing (face/resample.h). The jaw is left to the renderer, which
// derives it from the weights with the rig (has_jaw = false, docs/animation-format.md).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "app/face_pipeline.h"
#include "audio/audio.h"
#include "audio/features.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "face/resample.h"
#include "face/synthesis.h"
#include "scene/animation.h"

namespace speechface::app {
namespace fs = std::filesystem;

namespace {

struct AnimateArgs {
  fs::path wav, model, out;
  std::string method = "psv-mge";  // lowest lip-closure error, E below psv-mlpg (docs/results.md)
  double fps = 25;
  std::string format;  // json | csv; empty: from the extension of --out (json otherwise)
};

// Below this many feature frames (100 ms) a failed recognition means "too short to say
// anything", and the face stays closed; a longer utterance that fails is a real error.
constexpr Eigen::Index kShortAudioFrames = 10;

nlohmann::json debug_json(const face::Synthesis& s, double rate) {
  nlohmann::json phone = nlohmann::json::array(), state = nlohmann::json::array(), prev = nlohmann::json::array(),
                 next = nlohmann::json::array(), level = nlohmann::json::array();
  for (const face::FrameDebug& f : s.track) {
    phone.push_back(f.phone);
    state.push_back(f.state);
    prev.push_back(f.prev_viseme);
    next.push_back(f.next_viseme);
    level.push_back(face::to_string(f.level));
  }
  nlohmann::json counts = nlohmann::json::object();
  for (int l = 0; l < 4; ++l)
    counts[face::to_string(static_cast<face::BackoffLevel>(l))] = s.level_counts[static_cast<std::size_t>(l)];
  return {{"rate", rate},          {"first_frame_time", audio::frame_time(0)},
          {"phone", phone},        {"state", state},
          {"prev_viseme", prev},   {"next_viseme", next},
          {"backoff", level},      {"backoff_counts", counts}};
}

std::string debug_csv(const face::Synthesis& s) {
  std::ostringstream csv;
  csv << "frame,time,phone,state,prev_viseme,next_viseme,backoff\n";
  for (std::size_t t = 0; t < s.track.size(); ++t) {
    const face::FrameDebug& f = s.track[t];
    csv << t << ',' << audio::frame_time(static_cast<int>(t)) << ',' << f.phone << ',' << f.state << ','
        << f.prev_viseme << ',' << f.next_viseme << ',' << face::to_string(f.level) << '\n';
  }
  return csv.str();
}

void animate(const AnimateArgs& a) {
  const face::Method method = face::parse_method(a.method);
  std::string format = a.format;
  if (format.empty()) format = a.out.extension() == ".csv" ? "csv" : "json";
  const SpeechFaceModel model = load_speechface_model(a.model);
  const hmm::HmmSet& set = model.phones.hmms;

  // Streamed: a long recording is never held as samples, only as its 100 Hz features.
  const auto [features, duration] = audio::read_features(a.wav);

  StatePath path;
  if (features.rows() > 0) {
    try {
      path = to_state_path(set, hmm::recognize(set, model.phones.bigram, features, model.phones.decode));
    } catch (const Error& e) {
      if (features.rows() >= kShortAudioFrames) throw Error(a.wav.string() + ": " + e.what());
      std::fprintf(stderr, "animate: %s is %.0f ms long, too short to recognise: closed mouth\n", a.wav.c_str(),
                   1000 * duration);
    }
  }
  if (path.phone.empty() && features.rows() > 0) {
    // Too short: every frame is the leading silence, whose mean is the closed mouth.
    path.phone.assign(static_cast<std::size_t>(features.rows()), set.silence_name);
    path.state.assign(static_cast<std::size_t>(features.rows()), 0);
  }
  const int k = model.face.pca.num_components();
  face::Synthesis synthesis;
  if (!path.phone.empty()) synthesis = face::synthesize_detailed(model.face.tables, path.phone, path.state, method);

  // 100 Hz -> fps. Feature frame t is centred at frame_time(t); output frame j shows j / fps.
  const long frames = std::lround(duration * a.fps);
  Eigen::MatrixXd weights = Eigen::MatrixXd::Zero(frames, k);  // no audio frames: the closed mouth
  if (synthesis.weights.rows() > 0) {
    face::ResampleOptions options;
    options.output_start_s = -audio::frame_time(0);
    options.output_frames = frames;
    weights = face::resample(synthesis.weights, model.face.frame_rate, a.fps, options);
  }
  scene::Animation anim;
  anim.fps = a.fps;
  anim.components = k;
  anim.has_jaw = false;
  for (Eigen::Index j = 0; j < weights.rows(); ++j) {
    scene::FaceState state;
    for (int q = 0; q < k; ++q) state.weights.push_back(static_cast<float>(weights(j, q)));
    anim.frames.push_back(std::move(state));
  }

  if (!a.out.parent_path().empty()) fs::create_directories(a.out.parent_path());
  if (format == "csv") {
    scene::write_animation_csv(a.out, anim);
    write_file_atomic(fs::path(a.out.string() + ".debug.csv"), debug_csv(synthesis));
  } else {
    nlohmann::json j = scene::animation_to_json(anim);
    j["debug"] = debug_json(synthesis, model.face.frame_rate);
    write_file_atomic(a.out, j.dump(1) + "\n");
  }
  const auto& c = synthesis.level_counts;
  std::printf("%s: %ld frames at %g fps (%.2f s), method %s; 100 Hz lookups: %d psv, %d sv, %d v, %d fallback\n",
              a.out.c_str(), frames, a.fps, duration, face::to_string(method), c[0], c[1], c[2], c[3]);
}

}  // namespace

void animate_speech(const fs::path& wav, const fs::path& model, const std::string& method, double fps,
                    const fs::path& out, const std::string& format) {
  animate(AnimateArgs{wav, model, out, method, fps, format});
}

void add_animate_command(CLI::App& root) {
  auto a = std::make_shared<AnimateArgs>();
  CLI::App* cmd = root.add_subcommand("animate", "Speech -> face parameters per video frame (ANIM, JSON or CSV)");
  cmd->add_option("WAV", a->wav, "Speech file (any rate, any channels)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--model", a->model, "Model folder from `speechface face train`")->required();
  cmd->add_option("--out", a->out, "Animation file to write")->required();
  cmd->add_option("--method", a->method, "v, sv, psv (the paper), v-mlpg, sv-mlpg, psv-mlpg, v-mge, sv-mge, psv-mge (docs/face-model.md)")->capture_default_str();
  cmd->add_option("--fps", a->fps, "Output frame rate")->check(CLI::Range(1.0, 1000.0))->capture_default_str();
  cmd->add_option("--format", a->format, "json or csv (default: from --out's extension)")
      ->check(CLI::IsMember({"json", "csv"}));
  cmd->callback([a] { animate(*a); });
}

}  // namespace speechface::app
