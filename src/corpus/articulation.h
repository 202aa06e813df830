// The articulatory model that moves the paper's half-face marker layout from a timed
// phone sequence (docs/corpus-model.md): per-phone targets for six articulatory
// parameters, blended with Cohen-Massaro dominance functions so every phone is shaped
// by the phones before AND after it, then turned into 3-D marker positions (mm, 100 Hz)
// by a jaw rotation and lip / cheek / forehead displacement fields, small rigid head
// motion and measurement noise.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "core/marker_layout.h"
#include <vector>

#include "corpus/generate_phones.h"
#include "markers/markers.h"

namespace speechface::corpus {

// The paper's marker layout (core/marker_layout.h).
using speechface::face_marker_names;
using speechface::head_marker_names;

// How the phones' targets combine in time (docs/corpus-model.md):
// - cohen_massaro: every phone's target weighted by its dominance function (Cohen &
//   Massaro 1993); all phones compete at every instant;
// - ohman: a smooth vowel-to-vowel carrier with consonant gestures superposed on it where
//   they specify a parameter (Ohman 1966/1967; Keating 1988's underspecified "windows"),
//   driven through critically damped second-order articulators (Saltzman & Munhall 1989).
enum class CoarticulationModel { cohen_massaro, ohman };
// "cohen-massaro" or "ohman"; anything else throws Error naming the two.
CoarticulationModel coarticulation_model(const std::string& name);
std::string model_name(CoarticulationModel model);

// The six articulatory parameters at one instant.
struct Articulation {
  double jaw = 0;          // jaw opening, 0 closed .. 1 the speaker's widest speech opening
  double lip_gap_mm = 0;   // vertical distance lip_upper - lip_lower; <= 0 means pressed shut
  double spread = 0;       // lip-corner spreading, 0..1 (/i/)
  double round = 0;        // rounding + protrusion, 0..1 (/u/, /w/)
  double labiodental = 0;  // lower lip drawn under the upper teeth, 0..1 (/f/, /v/)
  double puff = 0;         // cheek bulge from intra-oral pressure, 0..1 (/p/, /b/)
};

// One speaker's face: rest geometry (closed mouth, head frame: x to the speaker's left,
// y up, z forward out of the face, origin between the ear canals) and gesture sizes.
struct SpeakerFace {
  std::vector<Eigen::Vector3d> rest;  // face markers then head markers, mm
  Eigen::Vector3d jaw_pivot;          // a point on the jaw's rotation axis (along x)
  double jaw_max_deg = 10;            // rotation at jaw = 1
  double lip_scale = 1;               // scales lip gaps, spreading, rounding
  double head_motion_scale = 1;       // scales the rigid head motion
};

// The average adult face of the model (seed-free), and one varied speaker per seed.
SpeakerFace average_speaker_face();
SpeakerFace make_speaker_face(uint64_t seed);

// Token-to-token variation: a speaker never says a word twice the same way. All zero (the
// default) gives the deterministic model of earlier corpora; docs/corpus-model.md gives
// the magnitudes `corpus make --variation speech` uses and where they come from.
struct TokenVariation {
  double effort_sd = 0;     // per utterance: every gesture's size scaled by N(1, sd)
  double jaw_sd = 0;        // per phone token: jaw target + N(0, sd) (units of the widest opening)
  double lip_gap_sd_mm = 0; // per open phone token: lip-gap target + N(0, sd) mm (closures stay shut)
  double shape_sd = 0;      // per phone token: spread and rounding targets + N(0, sd)
  double timing_sd_s = 0;   // per phone token: its gesture's centre moves by N(0, sd) seconds
  bool any() const { return effort_sd > 0 || jaw_sd > 0 || lip_gap_sd_mm > 0 || shape_sd > 0 || timing_sd_s > 0; }
};

struct AnimationOptions {
  double rate = 100;               // frames per second (OPTOTRAK's 100 Hz)
  double noise_limit_mm = 0.15;    // measurement noise: normal, sigma = limit / 3, truncated
  bool head_motion = true;         // small rigid head motion applied to all markers
  TokenVariation variation;        // drawn from the motion seed
  CoarticulationModel model = CoarticulationModel::cohen_massaro;
};

// The blended parameters at `times` (seconds) for `phones` whose sample ranges are at
// `sample_rate`. Phones of an unknown symbol throw Error.
std::vector<Articulation> articulate(Language language, const std::vector<TimedPhone>& phones,
                                     int sample_rate, const std::vector<double>& times,
                                     const TokenVariation& variation = {}, uint64_t variation_seed = 0,
                                     CoarticulationModel model = CoarticulationModel::cohen_massaro);

// Marker trajectories for an utterance of `duration_samples` at `sample_rate`: enough
// frames to cover the audio (frames = ceil(duration * rate)). `motion_seed` draws the
// head motion and the noise.
markers::MarkerData animate_face(Language language, const std::vector<TimedPhone>& phones, int sample_rate,
                        int64_t duration_samples, const SpeakerFace& speaker, uint64_t motion_seed,
                        const AnimationOptions& options = {});

}  // namespace speechface::corpus
