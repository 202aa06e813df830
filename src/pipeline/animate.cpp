#include "pipeline/animate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "audio/audio.h"
#include "audio/features.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/toml_place.h"
#include "face/resample.h"
#include "hmm/decode.h"
#include "pipeline/alignment.h"
#include "pipeline/uncertain_recognition.h"

namespace speechface::pipeline {
namespace fs = std::filesystem;

Recognizer parse_recognizer(const std::string& name) {
  if (name == "words") return Recognizer::words;
  if (name == "phones") return Recognizer::phones;
  throw Error("recognizer: " + expected_one_of(name, {"words", "phones"}));
}

const char* to_string(Recognizer r) { return r == Recognizer::words ? "words" : "phones"; }

Recognizer default_recognizer(const std::string& language) {
  return language == "en" ? Recognizer::words : Recognizer::phones;
}

Recognizer choose_recognizer(const std::string& name, const std::string& language) {
  const Recognizer r = name.empty() ? default_recognizer(language) : parse_recognizer(name);
  if (r == Recognizer::words && language != "en")
    throw Error("--recognizer words: PocketSphinx's model is English; use --recognizer phones for --lang " + language);
  return r;
}

namespace {
// The heard words read as a script is (phones_of_text: espeak-ng, the model's pause names, a
// short pause between words), not by the pronunciation PocketSphinx chose: where the words are
// right the face is then the script's face, which is what the words path stands in for; its
// dictionary's variants ("or(2)" = ER where a script reads AO R) made the two differ where
// nothing was misheard (docs/benchmarks.md, "The heard words read as a script is"). Empty, with a
// message, when the model has no HMM for one of their phones (a model trained on another phone
// set, e.g. a generated corpus's): the phone loop then.
std::vector<std::string> phones_of_words(const hmm::HmmSet& set, const std::vector<words::RecognizedWord>& heard) {
  std::string text;
  for (const words::RecognizedWord& w : heard) text += (text.empty() ? "" : " ") + w.word;
  std::vector<std::string> phones = phones_of_text(text, "en", kDefaultWordPauses, set.pauses);
  for (const std::string& p : phones)
    if (set.find(p) < 0) {
      std::fprintf(stderr, "animate: the model has no HMM for the phone %s (of \"%s\"), so it cannot align "
                   "PocketSphinx's words; the phone loop instead\n", p.c_str(), text.c_str());
      return {};
    }
  return phones;
}
}  // namespace

face::Method resolve_method(const face::FaceModelFile& model, const std::string& requested) {
  return requested.empty() ? face::default_method(model) : face::parse_method(requested);
}

namespace {
// Words the audio does not follow in only part of a recording keep the rest: at most this
// share of its frames goes to the phone loop, more and the whole does (a recording misheard
// throughout).
constexpr double kMaxLoopShare = 0.5;

// `stretches` widened to the boundaries of the phones of `path` they start and end in, so
// that no phone is cut short by the loop's states standing in (merged where they then meet).
std::vector<ScriptCheck::Stretch> whole_phones(const StatePath& path, const std::vector<ScriptCheck::Stretch>& stretches) {
  const int n = static_cast<int>(path.phone.size());
  std::vector<ScriptCheck::Stretch> out;
  for (ScriptCheck::Stretch s : stretches) {
    s.first = std::clamp(s.first, 0, n);
    s.last = std::clamp(s.last, s.first, n);
    while (s.first > 0 && s.first < n && path.phone[static_cast<std::size_t>(s.first - 1)] == path.phone[static_cast<std::size_t>(s.first)])
      --s.first;
    while (s.last > 0 && s.last < n && path.phone[static_cast<std::size_t>(s.last)] == path.phone[static_cast<std::size_t>(s.last - 1)])
      ++s.last;
    if (!out.empty() && out.back().last >= s.first) out.back().last = std::max(out.back().last, s.last);
    else if (s.last > s.first) out.push_back(s);
  }
  return out;
}

// What PocketSphinx hears in `samples`, or the words the caller heard already.
std::vector<words::RecognizedWord> hear_words(const AnimateOptions& options, std::span<const float> samples) {
  return options.heard_words ? *options.heard_words : words::WordRecognizer(options.words).recognize(samples);
}

// The words' phones aligned as a script's (adapted, checked against free recognition). False,
// with a message, when the audio does not follow words PocketSphinx is unsure of throughout
// (the check's mean, or windows over most of the recording): the caller then takes the phone
// loop. Where it does not follow them only in stretches, those go to result.loop_stretches
// and the caller puts the phone loop's states there: the words' elsewhere.
// `hearing`: the HMMs that hear the voice, with the recognitions they were chosen on
// (SpeechFaceModel::hear).
bool words_alignment(const SpeechFaceModel& model, const hmm::Hearing& hearing, const Eigen::MatrixXf& features,
                     AnimationResult& result, const AnimateOptions& options, StatePath& path) {
  ScriptCheckOptions check = options.script_check;
  check.refuse = false;
  check.adapt = check.adapt && options.speaker.adaptation != Adaptation::off;
  const std::vector<std::string> phones = phones_of_words(hearing.model->hmms, result.words);
  if (phones.empty()) return false;
  const ScriptAlignment aligned = align_script(*hearing.model, features, phones, check, hearing.heard ? &*hearing.heard : nullptr);
  // The frame check doubts right scripts on voices the HMMs never heard (issue 36), so it
  // overrules the words only where PocketSphinx is unsure of them too (a synthetic voice
  // it mishears; a voice the HMMs know, whose doubt is then worth trusting).
  const bool doubted = !aligned.check.matches && mean_posterior(result.words) < kMinWordConfidence;
  if (doubted) {
    int frames_doubted = 0;
    for (const ScriptCheck::Stretch& s : aligned.check.doubted) frames_doubted += s.last - s.first;
    if (aligned.check.doubted.empty() || frames_doubted > kMaxLoopShare * static_cast<double>(features.rows())) {
      std::fprintf(stderr, "animate: the recognised words do not fit the audio from %.2f s on and PocketSphinx is unsure "
                   "of them (mean posterior %.2f); the phone loop instead\n",
                   aligned.check.parting_time_s(), mean_posterior(result.words));
      return false;
    }
  }
  result.script_check = aligned.check;
  if (check.adapt) result.adaptation = mllr_note(aligned.mllr);
  path = table_state_path(model.phones, *hearing.model, features, aligned.path, phones, check.adapt, check.mllr,
                          hearing.own ? &*hearing.own : nullptr);
  if (doubted) {
    result.loop_stretches = whole_phones(path, aligned.check.doubted);
    for (const ScriptCheck::Stretch& s : result.loop_stretches)
      std::fprintf(stderr, "animate: the recognised words do not fit the audio from %.2f to %.2f s and PocketSphinx is "
                   "unsure of them (mean posterior %.2f); the phone loop there\n",
                   audio::frame_time(s.first), audio::frame_time(s.last), mean_posterior(result.words));
  }
  return true;
}

// `path` with `loop`'s states on `stretches`' frames.
void splice(StatePath& path, const StatePath& loop, const std::vector<ScriptCheck::Stretch>& stretches) {
  for (const ScriptCheck::Stretch& s : stretches)
    for (int t = s.first; t < s.last && t < static_cast<int>(std::min(path.phone.size(), loop.phone.size())); ++t) {
      path.phone[static_cast<std::size_t>(t)] = loop.phone[static_cast<std::size_t>(t)];
      path.state[static_cast<std::size_t>(t)] = loop.state[static_cast<std::size_t>(t)];
    }
}
}  // namespace

AnimationResult animate(const Eigen::MatrixXf& features, double duration_s, const SpeechFaceModel& model,
                        const AnimateOptions& options, const std::string& where, std::span<const float> samples) {
  if (!(options.fps > 0) || !std::isfinite(options.fps)) throw Error(where + ": the frame rate must be positive");
  // A recording shorter than one output frame gives an empty animation, which would pass
  // for a result: say so instead.
  if (std::lround(duration_s * options.fps) < 1)
    throw Error(where + ": " + std::to_string(1000.0 * duration_s) + " ms of audio is shorter than one frame at " +
                std::to_string(options.fps) + " fps; nothing to animate");
  AnimationResult result;
  result.method = resolve_method(model.face, options.method);
  result.duration_s = duration_s;
  result.frame_rate = model.face.frame_rate;
  const int k = model.face.pca.num_components();
  StatePath path;
  // Without a script: how sure recognition was of each frame (uncertain_recognition.h).
  hmm::LoopPosteriors soft;
  const bool blend = options.posterior_scale > 0;
  if (features.rows() > 0) {
    try {
      // Which HMMs hear this voice (the model's own, or its many voices'): they recognise it
      // and check the script; the own HMMs then place the states (table_state_path).
      // The free recognitions the choice was made on are reused below, not decoded again.
      const hmm::Hearing hearing = model.hear(features);
      const hmm::PhoneModel& phones = *hearing.model;
      const hmm::HmmSet& set = phones.hmms;
      const hmm::DecodedPath* heard = hearing.heard ? &*hearing.heard : nullptr;
      const hmm::DecodedPath* own_heard = hearing.own ? &*hearing.own : nullptr;
      result.hmms = model.is_many_voices(phones) ? hmm::kManyVoicesFolder : "own";
      if (options.script_phones) {
        // `--adapt off` turns the script path's speaker adaptation off too.
        ScriptCheckOptions check = options.script_check;
        check.adapt = check.adapt && options.speaker.adaptation != Adaptation::off;
        ScriptAlignment aligned;
        // Checked and aligned on the features warped to the speaker (VTLN) when asked.
        const SpeakerRecognition speaker =
            warp_for_script(phones, samples, features, heard, check.adapt ? options.speaker.adaptation : Adaptation::off);
        const bool warped = speaker.warp != 1.0f;
        const Eigen::MatrixXf& checked = warped ? speaker.features : features;
        const hmm::DecodedPath* checked_heard = warped ? &speaker.path : heard;
        if (!options.script_words.empty() && (!samples.empty() || options.heard_words)) {
          result.words = hear_words(options, samples);
          WordCheck words;
          aligned = align_script_with_words(phones, checked, *options.script_phones, options.script_words,
                                            result.words, check, &words, checked_heard);
          result.word_check = words;
        } else {
          aligned = align_script(phones, checked, *options.script_phones, check, checked_heard);
        }
        result.script_check = aligned.check;
        if (check.adapt) result.adaptation = adaptation_note(speaker.note, aligned.mllr);
        path = table_state_path(model.phones, phones, features, aligned.path, *options.script_phones, check.adapt,
                                check.mllr, own_heard);
        result.source = "script";
      } else {
        bool words_heard = false;
        if (options.recognizer == Recognizer::words && (!samples.empty() || options.heard_words)) {
          result.words = hear_words(options, samples);
          // No word at all (silence, a breath, noise): the closed mouth below, not invented
          // speech; misrecognised words the audio does not follow: the phone loop.
          // Even words PocketSphinx is unsure of beat the phone loop on real voices (their
          // phones are a dictionary's); where they are wrong the audio does not follow them.
          words_heard = result.words.empty() || words_alignment(model, hearing, features, result, options, path);
          if (words_heard) result.source = "words";
        }
        // The face follows recognition's uncertainty with the HMMs it was trained through;
        // the many voices' states are realigned to those (table_state_path), their
        // posteriors are not.
        const bool soft_faces = blend && !model.is_many_voices(phones);
        // The phone loop's states, adapted to the speaker unless adaptation is off; with
        // `soft`, the posteriors the face then follows.
        auto loop_path = [&](bool with_soft) {
          if (options.speaker.adaptation != Adaptation::off && !samples.empty()) {
            const SpeakerRecognition r = recognize_speaker(phones, samples, options.speaker, &features, heard);
            const Adaptation a = options.speaker.adaptation;
            const bool mllr = a == Adaptation::mllr || a == Adaptation::on;
            if (with_soft)  // with the HMMs and features the path was decoded with (adapted, warped)
              soft = hmm::loop_posteriors(r.adapted ? *r.adapted : set, phones.bigram, r.features,
                                          phones.decode, options.posterior_scale);
            if (!words_heard) result.adaptation = r.note;
            return table_state_path(model.phones, phones, features, r.path, {}, mllr, options.speaker.mllr, own_heard);
          }
          if (with_soft) soft = hmm::loop_posteriors(set, phones.bigram, features, phones.decode, options.posterior_scale);
          return table_state_path(model.phones, phones, features,
                                  heard ? *heard : hmm::recognize_path(set, phones.bigram, features, phones.decode), {},
                                  false);
        };
        if (!words_heard) {
          path = loop_path(soft_faces);
          result.source = "recognised";
        } else if (!result.loop_stretches.empty()) {
          splice(path, loop_path(false), result.loop_stretches);
        }
      }
    } catch (const Error& e) {
      if (features.rows() >= kShortAudioFrames) throw Error(where + ": " + e.what());
      std::fprintf(stderr, "animate: %s is %.0f ms long, too short to %s: closed mouth\n", where.c_str(),
                   1000 * duration_s, options.script_phones ? "align" : "recognise");
    }
  }
  const hmm::HmmSet& set = model.phones.hmms;  // the path's states are the own HMMs' (table_state_path)
  if (path.phone.empty() && features.rows() > 0) {
    // Too short, or no word heard: every frame is the leading silence, whose mean is the
    // closed mouth.
    path.phone.assign(static_cast<std::size_t>(features.rows()), set.pauses.silence);
    path.state.assign(static_cast<std::size_t>(features.rows()), 0);
    if (result.source.empty()) result.source = "too-short";
  }
  if (!path.phone.empty())
    result.synthesis = face::synthesize_detailed(model.face.tables, path.phone, path.state, result.method);
  if (soft.gamma.rows() > 0 && soft.gamma.rows() == result.synthesis.weights.rows())
    result.synthesis.weights =
        expected_face_weights(model.face.tables, set, soft, path, result.synthesis.weights);
  // Lips closed on the phones that close them (face/lip_closure.h; off in models without).
  if (!path.phone.empty())
    face::close_lips(model.face.closure, face::LipGap(model.face.pca), path.phone, result.synthesis.weights);

  // 100 Hz -> fps. Feature frame t is centred at frame_time(t); output frame j shows j / fps.
  const long frames = std::lround(duration_s * options.fps);
  Eigen::MatrixXd weights = Eigen::MatrixXd::Zero(frames, k);  // no audio frames: the closed mouth
  if (result.synthesis.weights.rows() > 0) {
    face::ResampleOptions resample;
    resample.output_start_s = -audio::frame_time(0);
    resample.output_frames = frames;
    weights = face::resample(result.synthesis.weights, model.face.frame_rate, options.fps, resample);
  }
  scene::Animation& anim = result.animation;
  anim.fps = options.fps;
  anim.components = k;
  anim.has_jaw = false;
  for (Eigen::Index j = 0; j < weights.rows(); ++j) {
    scene::FaceState state;
    for (int q = 0; q < k; ++q) state.weights.push_back(static_cast<float>(weights(j, q)));
    anim.frames.push_back(std::move(state));
  }
  // The model's numbers are checked finite when read; their products can still leave what a
  // renderer can morph: refuse that here, naming the model, not at render time.
  for (const scene::FaceState& f : anim.frames)
    for (const float w : f.weights)
      if (!(std::abs(w) <= scene::kMaxFaceWeight))
        throw Error(where + ": the face model gives a weight of " + std::to_string(w) + ", beyond +-" +
                    std::to_string(static_cast<int>(scene::kMaxFaceWeight)) + ": is face.json damaged?");
  add_eye_motion(anim, options.eyes);
  add_brow_motion(anim, samples, options.brows);
  return result;
}

AnimationResult animate_file(const fs::path& wav, const SpeechFaceModel& model, const AnimateOptions& options) {
  const bool adapting = options.speaker.adaptation != Adaptation::off && !options.script_phones;
  const bool hearing_words = options.script_phones ? !options.script_words.empty() : options.recognizer == Recognizer::words;
  if (adapting || hearing_words || options.brows.enabled) {  // these need the samples, not only the features
    const std::vector<float> samples = audio::read_speech(wav);
    return animate(audio::compute_features(samples), static_cast<double>(samples.size()) / audio::kSampleRate, model,
                   options, wav.string(), samples);
  }
  const auto [features, duration] = audio::read_features(wav);
  return animate(features, duration, model, options, wav.string());
}

nlohmann::json debug_json(const AnimationResult& result) {
  const face::Synthesis& s = result.synthesis;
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
  nlohmann::json j = {{"rate", result.frame_rate}, {"first_frame_time", audio::frame_time(0)},
                      {"phone", phone},            {"state", state},
                      {"prev_viseme", prev},       {"next_viseme", next},
                      {"backoff", level},          {"backoff_counts", counts},
                      {"source", result.source},   {"hmms", result.hmms}};
  if (result.source == "words" || !result.words.empty()) {
    nlohmann::json heard = nlohmann::json::array();
    for (const words::RecognizedWord& w : result.words)
      heard.push_back({{"word", w.word}, {"start", w.start_s}, {"end", w.end_s}, {"posterior", w.posterior}});
    j["words"] = std::move(heard);
  }
  // How well the script (or the heard words, read as one) fits the audio: what the check's
  // limits were compared with, so a user sees how near a refusal the recording came.
  if (result.source == "script" || result.source == "words") {
    const ScriptCheck& c = result.script_check;
    nlohmann::json check = {{"matches", c.matches},
                            {"mean_gap", c.mean_gap},
                            {"worst_window_gap", c.worst_gap},
                            {"worst_window_start", c.worst_window_s},
                            {"null_mean_gap", c.null_mean_gap},
                            {"null_worst_window_gap", c.null_worst_gap}};
    if (result.word_check) {
      const WordCheck& w = *result.word_check;
      check["words"] = {{"script_words", w.script_words}, {"heard_words", w.heard_words}, {"matched", w.matched},
                        {"agreement", w.agreement},       {"confidence", w.confidence},   {"decides", w.decides}};
    }
    j["script_check"] = std::move(check);
  }
  if (!result.loop_stretches.empty()) {
    nlohmann::json stretches = nlohmann::json::array();
    for (const ScriptCheck::Stretch& stretch : result.loop_stretches)
      stretches.push_back({{"start", audio::frame_time(stretch.first)}, {"end", audio::frame_time(stretch.last)}});
    j["phone_loop_stretches"] = std::move(stretches);
  }
  return j;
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

void write_animation(const fs::path& out, const AnimationResult& result, std::string format) {
  if (format.empty()) format = out.extension() == ".csv" ? "csv" : "json";
  if (!out.parent_path().empty()) fs::create_directories(out.parent_path());
  if (format == "csv") {
    scene::write_animation_csv(out, result.animation);
    write_file_atomic(fs::path(out.string() + ".debug.csv"), debug_csv(result.synthesis));
  } else if (format == "json") {
    nlohmann::json j = scene::animation_to_json(result.animation);
    j["debug"] = debug_json(result);
    write_file_atomic(out, j.dump(1) + "\n");
  } else {
    throw Error(out.string() + ": unknown animation format '" + format + "' (expected json or csv)");
  }
}

}  // namespace speechface::pipeline
