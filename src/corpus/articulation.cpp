#include "corpus/articulation.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>

#include "core/error.h"
#include "corpus/articulation_gestures.h"
#include "corpus/generate_random.h"

namespace speechface::corpus {

using detail::as_array;
using detail::from_array;
using detail::Gesture;
using detail::kParams;

namespace {

constexpr double kPi = 3.141592653589793;

// Indices into the marker list (face markers, then head markers).
enum Marker {
  kLipUpper, kLipLower, kLipCorner, kLipUpperSide, kLipLowerSide,
  kCheek1, kCheek2, kCheek3, kCheek4, kCheek5, kCheek6, kCheek7,
  kForehead1, kForehead2,
  kHead1, kHead2, kHead3, kHead4,
  kMarkerCount
};
constexpr int kFaceMarkerCount = kHead1;

// How much of the jaw's rotation each marker's skin follows: the lower lip and chin
// ride on the mandible, the corner and cheeks partly, the upper lip and forehead not.
constexpr std::array<double, kMarkerCount> kJawWeight = {
    0.0, 1.0, 0.5, 0.0, 0.95, 0.1, 0.5, 1.0, 0.3, 0.9, 0.03, 0.75, 0.0, 0.0, 0, 0, 0, 0};

}  // namespace

std::vector<Gesture> detail::gestures_of(Language language, const std::vector<TimedPhone>& phones, int sample_rate) {
  std::vector<Gesture> out;
  for (const TimedPhone& p : phones) {
    const detail::PhoneGesture& g = detail::phone_gesture(language, p.phone);
    const double start = static_cast<double>(p.start) / sample_rate;
    const double end = static_cast<double>(p.end) / sample_rate;
    Gesture base;
    base.place = g.place;
    base.start = start;
    base.end = end;
    base.alpha = as_array(g.dominance);
    base.rate_before = g.rate_before;
    base.rate_after = g.rate_after;
    if (g.plateau) {
      base.centre = 0.5 * (start + end);
      base.half_width = 0.5 * (end - start);
      base.target = as_array(g.target);
      out.push_back(base);
    } else if (g.has_second) {
      // A diphthong glides: its two targets sit at a quarter and three quarters.
      Gesture first = base, second = base;
      first.centre = start + 0.25 * (end - start);
      first.target = as_array(g.target);
      second.centre = start + 0.75 * (end - start);
      second.target = as_array(g.second);
      out.push_back(first);
      out.push_back(second);
    } else {
      base.centre = 0.5 * (start + end);
      base.target = as_array(g.target);
      out.push_back(base);
    }
  }
  return out;
}

namespace {

// Cohen-Massaro: D(t) = alpha * exp(-rate * tau), tau the time from the gesture's centre
// (or plateau), rate the anticipatory one before the centre and the carry-over one after.
Articulation blend(const std::vector<Gesture>& gestures, double t) {
  std::array<double, kParams> sum{}, weight{};
  for (const Gesture& g : gestures) {
    const double offset = t - g.centre;
    const double tau = std::max(0.0, std::abs(offset) - g.half_width);
    const double shape = std::exp(-(offset < 0 ? g.rate_before : g.rate_after) * tau);
    for (int k = 0; k < kParams; ++k) {
      const double d = g.alpha[k] * shape;
      sum[k] += d * g.target[k];
      weight[k] += d;
    }
  }
  for (int k = 0; k < kParams; ++k) sum[k] = weight[k] > 0 ? sum[k] / weight[k] : 0.0;
  return from_array(sum);
}

Eigen::Vector3d rotate_about_x(const Eigen::Vector3d& p, const Eigen::Vector3d& pivot, double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX()) * (p - pivot) + pivot;
}

// The face of one frame in the head frame, before head motion and noise.
std::vector<Eigen::Vector3d> shape_face(const SpeakerFace& s, const Articulation& a) {
  std::vector<Eigen::Vector3d> p = s.rest;
  // 1. Jaw: a rotation about a lateral axis through the effective pivot (below the
  //    condyle, standing in for its rotation + forward glide).
  const double angle = s.jaw_max_deg * kPi / 180.0 * std::clamp(a.jaw, 0.0, 1.2);
  for (int m = 0; m < kFaceMarkerCount; ++m)
    if (kJawWeight[m] > 0) p[m] += kJawWeight[m] * (rotate_about_x(p[m], s.jaw_pivot, angle) - p[m]);

  // 2. Lip gap: the lips add to (or, pressing shut, take back) what the jaw opened; the
  //    lower lip does two thirds. Pressed lips (gap <= 0) meet.
  const double gap = std::max(0.0, a.lip_gap_mm) * s.lip_scale;
  const double jaw_gap = p[kLipUpper].y() - p[kLipLower].y();
  const double extra = gap - jaw_gap;
  p[kLipUpper].y() += 0.35 * extra;
  p[kLipLower].y() -= 0.65 * extra;
  p[kLipUpperSide].y() += 0.7 * 0.35 * extra;
  p[kLipLowerSide].y() -= 0.7 * 0.65 * extra;
  p[kLipCorner].y() -= 0.15 * extra;

  // 3. Spreading pulls the corners out and back and the cheeks with them.
  const double sp = a.spread * s.lip_scale;
  p[kLipCorner] += sp * Eigen::Vector3d(4.0, 1.0, -1.5);
  p[kLipUpperSide] += sp * Eigen::Vector3d(2.0, 0.3, -0.7);
  p[kLipLowerSide] += sp * Eigen::Vector3d(2.0, 0.3, -0.7);
  p[kLipUpper].z() -= 0.5 * sp;
  p[kLipLower].z() -= 0.5 * sp;
  p[kCheek1] += sp * Eigen::Vector3d(1.5, 1.0, 0.0);
  p[kCheek2] += sp * Eigen::Vector3d(2.5, 0.5, -0.5);
  p[kCheek4] += sp * Eigen::Vector3d(1.0, 0.6, 0.0);
  p[kCheek6] += sp * Eigen::Vector3d(0.3, 0.4, 0.0);

  // 4. Rounding draws the corners in and pushes the lips forward.
  const double r = a.round * s.lip_scale;
  p[kLipCorner] += r * Eigen::Vector3d(-6.0, 0.0, 3.0);
  p[kLipUpperSide] += r * Eigen::Vector3d(-3.0, 0.0, 4.0);
  p[kLipLowerSide] += r * Eigen::Vector3d(-3.0, 0.0, 4.0);
  p[kLipUpper].z() += 5.0 * r;
  p[kLipLower].z() += 5.0 * r;
  p[kCheek1] += r * Eigen::Vector3d(-0.8, 0.0, 0.5);
  p[kCheek2] += r * Eigen::Vector3d(-2.0, 0.0, 1.0);
  p[kCheek3] += r * Eigen::Vector3d(-0.5, 0.0, 0.8);

  // 5. Closing lips meet front to front: the lower lip's depth follows the upper lip's
  //    as the gap closes (the jaw rotation carried it back).
  const double contact = std::exp(-gap / 3.0);
  p[kLipLower].z() += contact * (p[kLipUpper].z() - p[kLipLower].z());
  p[kLipLowerSide].z() += 0.8 * contact * (p[kLipUpperSide].z() - p[kLipLowerSide].z());

  // 6. Labiodental: the lower lip is drawn back under the upper incisors.
  p[kLipLower].z() -= 4.0 * a.labiodental;
  p[kLipLowerSide].z() -= 2.5 * a.labiodental;

  // 7. Intra-oral pressure of /p b/ bulges the cheeks a little.
  p[kCheek2] += a.puff * Eigen::Vector3d(0.6, 0.0, 0.2);
  p[kCheek4] += a.puff * Eigen::Vector3d(0.8, 0.0, 0.0);
  p[kCheek5] += a.puff * Eigen::Vector3d(0.5, 0.0, 0.0);

  // 8. The forehead skin is stretched slightly by a wide jaw opening.
  const double jaw = std::clamp(a.jaw, 0.0, 1.2);
  p[kForehead1] += jaw * Eigen::Vector3d(0.0, -0.3, -0.1);
  p[kForehead2] += jaw * Eigen::Vector3d(0.0, -0.25, -0.1);
  return p;
}

// Slow rigid head motion: each of three angles and three offsets is a sum of three
// sinusoids of random phase (0.15 - 1.2 Hz), about a pivot in the neck.
struct HeadMotion {
  std::array<std::array<double, 3>, 6> amplitude{}, frequency{}, phase{};

  HeadMotion(detail::Rng& rng, double scale) {
    for (int c = 0; c < 6; ++c)
      for (int k = 0; k < 3; ++k) {
        // angles: up to ~0.6 degree in total; offsets: up to ~1.2 mm
        amplitude[c][k] = scale * (c < 3 ? 0.2 * kPi / 180.0 : 0.4) * rng.uniform(0.3, 1.0);
        frequency[c][k] = rng.uniform(0.15, 1.2);
        phase[c][k] = rng.uniform(0.0, 2.0 * kPi);
      }
  }
  double value(int c, double t) const {
    double v = 0;
    for (int k = 0; k < 3; ++k) v += amplitude[c][k] * std::sin(2.0 * kPi * frequency[c][k] * t + phase[c][k]);
    return v;
  }
  Eigen::Isometry3d pose(double t) const {
    const Eigen::Vector3d neck(0.0, -90.0, -30.0);
    const Eigen::Matrix3d rotation = (Eigen::AngleAxisd(value(2, t), Eigen::Vector3d::UnitZ()) *
                                      Eigen::AngleAxisd(value(1, t), Eigen::Vector3d::UnitY()) *
                                      Eigen::AngleAxisd(value(0, t), Eigen::Vector3d::UnitX()))
                                         .toRotationMatrix();
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = rotation;
    pose.translation() = neck - rotation * neck + Eigen::Vector3d(value(3, t), value(4, t), value(5, t));
    return pose;
  }
};

}  // namespace


SpeakerFace average_speaker_face() {
  SpeakerFace s;
  s.rest = {
      {0.0, -42.0, 100.0},   // lip_upper: midline of the upper lip's edge (stomion)
      {0.0, -42.3, 100.0},   // lip_lower: midline of the lower lip's edge
      {24.0, -43.0, 88.0},   // lip_corner
      {12.0, -40.0, 96.0},   // lip_upper_side
      {12.0, -45.0, 95.0},   // lip_lower_side
      {0.0, 85.0, 90.0},     // head_1..4: a rigid head band, not coplanar
      {65.0, 75.0, 30.0},
      {-65.0, 75.0, 30.0},
      {0.0, 105.0, -20.0}};
  // cheek_1 ... forehead_2 from the one layout table, after the lips.
  const Eigen::Vector3d stomion = s.rest[kLipUpper];
  std::vector<Eigen::Vector3d> sites;
  for (const MarkerSite& site : cheek_and_forehead_sites())
    sites.push_back(stomion + Eigen::Vector3d(site.from_stomion[0], site.from_stomion[1], site.from_stomion[2]));
  s.rest.insert(s.rest.begin() + kLipLowerSide + 1, sites.begin(), sites.end());
  s.jaw_pivot = {0.0, -25.0, 5.0};
  return s;
}

SpeakerFace make_speaker_face(uint64_t seed) {
  detail::Rng rng(seed, 0x5ea7e7);
  SpeakerFace s = average_speaker_face();
  const double size = rng.uniform(0.92, 1.08);
  for (auto& p : s.rest) p *= size;
  // Lips: the two midline markers move together so the closed mouth stays closed.
  const Eigen::Vector3d lip_shift(0.0, rng.normal() * 1.0, rng.normal() * 1.0);
  s.rest[kLipUpper] += lip_shift;
  s.rest[kLipLower] += lip_shift;
  for (int m = kLipCorner; m < kFaceMarkerCount; ++m) {
    const double sigma = m <= kLipLowerSide ? 0.5 : 1.2;
    s.rest[m] += sigma * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
  }
  s.jaw_pivot = s.jaw_pivot * size + Eigen::Vector3d(0.0, rng.normal() * 3.0, rng.normal() * 3.0);
  s.jaw_max_deg = rng.uniform(8.5, 11.5);
  s.lip_scale = rng.uniform(0.85, 1.15);
  s.head_motion_scale = rng.uniform(0.5, 1.5);
  return s;
}

// Moves every gesture's target and centre by its token's draw, and scales the whole
// utterance's gestures by its effort (around the rest posture: zero for every parameter).
void detail::vary(std::vector<Gesture>& gestures, const TokenVariation& v, uint64_t seed) {
  detail::Rng rng(seed, 0x7a71a7);
  const double effort = std::max(0.3, 1.0 + v.effort_sd * rng.normal());
  for (Gesture& g : gestures) {
    Articulation a = from_array(g.target);
    const bool shut = a.lip_gap_mm <= 0;  // a closure stays a closure, however it is said
    a.jaw = std::max(0.0, effort * a.jaw + v.jaw_sd * rng.normal());
    if (!shut) a.lip_gap_mm = std::max(0.5, effort * a.lip_gap_mm + v.lip_gap_sd_mm * rng.normal());
    a.spread = std::clamp(effort * a.spread + v.shape_sd * rng.normal(), 0.0, 1.0);
    a.round = std::clamp(effort * a.round + v.shape_sd * rng.normal(), 0.0, 1.0);
    g.target = as_array(a);
    const double shift = v.timing_sd_s * rng.normal();
    g.centre += shift;
    g.start += shift;
    g.end += shift;
  }
}

std::vector<Articulation> articulate(Language language, const std::vector<TimedPhone>& phones,
                                     int sample_rate, const std::vector<double>& times,
                                     const TokenVariation& variation, uint64_t variation_seed,
                                     CoarticulationModel model) {
  std::vector<Gesture> gestures = detail::gestures_of(language, phones, sample_rate);
  if (variation.any()) detail::vary(gestures, variation, variation_seed);
  if (model == CoarticulationModel::ohman) return detail::superpose_ohman(gestures, times);
  std::vector<Articulation> out;
  out.reserve(times.size());
  for (double t : times) out.push_back(blend(gestures, t));
  return out;
}

markers::MarkerData animate_face(Language language, const std::vector<TimedPhone>& phones, int sample_rate,
                        int64_t duration_samples, const SpeakerFace& speaker, uint64_t motion_seed,
                        const AnimationOptions& options) {
  const double duration = static_cast<double>(duration_samples) / sample_rate;
  const int frames = static_cast<int>(std::ceil(duration * options.rate - 1e-9));
  std::vector<double> times(static_cast<size_t>(frames));
  for (int f = 0; f < frames; ++f) times[static_cast<size_t>(f)] = f / options.rate;
  const std::vector<Articulation> track = articulate(language, phones, sample_rate, times, options.variation, motion_seed, options.model);

  markers::MarkerData data;
  data.labels = face_marker_names();
  data.labels.insert(data.labels.end(), head_marker_names().begin(), head_marker_names().end());
  data.rate = options.rate;
  data.first_frame = 1;
  data.units = "mm";
  data.resize(frames);

  detail::Rng rng(motion_seed, 0x4ead);
  const HeadMotion head(rng, speaker.head_motion_scale);
  const double sigma = options.noise_limit_mm / 3.0;
  for (int f = 0; f < frames; ++f) {
    const std::vector<Eigen::Vector3d> face = shape_face(speaker, track[static_cast<size_t>(f)]);
    const Eigen::Isometry3d pose = options.head_motion ? head.pose(times[static_cast<size_t>(f)])
                                                       : Eigen::Isometry3d::Identity();
    for (int m = 0; m < kMarkerCount; ++m) {
      Eigen::Vector3d p = pose * face[static_cast<size_t>(m)];
      if (options.noise_limit_mm > 0)
        for (int c = 0; c < 3; ++c) p[c] += rng.truncated_normal(sigma, options.noise_limit_mm);
      data.at(f, m) = p;
    }
  }
  return data;
}

CoarticulationModel coarticulation_model(const std::string& name) {
  if (name == "cohen-massaro") return CoarticulationModel::cohen_massaro;
  if (name == "ohman") return CoarticulationModel::ohman;
  throw Error("unknown coarticulation model '" + name + "' (expected cohen-massaro or ohman)");
}

std::string model_name(CoarticulationModel model) {
  return model == CoarticulationModel::ohman ? "ohman" : "cohen-massaro";
}

}  // namespace speechface::corpus
