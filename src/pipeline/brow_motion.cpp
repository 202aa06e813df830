#include "pipeline/brow_motion.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "audio/features.h"
#include "audio/pitch.h"
#include "core/seeded_random.h"
#include "pipeline/motion_curves.h"

namespace speechface::pipeline {

namespace {

constexpr double kMinSemitones = 2.0, kMaxSemitones = 9.0;
constexpr int kPeakRadius = 15;  // frames (150 ms): an accent is the highest F0 this near

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// Frame t's loudness in dB: the mean square over its 32 ms analysis window.
std::vector<double> frame_db(std::span<const float> samples, std::size_t frames) {
  std::vector<double> out(frames, -200.0);
  for (std::size_t t = 0; t < frames; ++t) {
    const std::size_t start = t * audio::kFrameShift, end = std::min(samples.size(), start + audio::kFrameLength);
    double e = 0;
    for (std::size_t i = start; i < end; ++i) e += static_cast<double>(samples[i]) * samples[i];
    if (end > start) out[t] = 10.0 * std::log10(e / static_cast<double>(end - start) + 1e-12);
  }
  return out;
}

// The raise's height (0..1) at time t.
double raise_at(const BrowRaise& r, double t) {
  const double d = t - r.peak_s;
  if (d <= -kBrowRise || d >= kBrowHold + kBrowFall) return 0.0;
  if (d < 0.0) return r.height * ease_in_out((d + kBrowRise) / kBrowRise);
  if (d <= kBrowHold) return r.height;
  return r.height * (1.0 - ease_in_out((d - kBrowHold) / kBrowFall));
}

}  // namespace

std::vector<BrowRaise> brow_raises(std::span<const float> samples, const BrowMotionOptions& options) {
  std::vector<BrowRaise> out;
  if (!options.enabled || samples.empty()) return out;
  const std::vector<double> f0 = audio::track_pitch(samples);
  const std::size_t n = f0.size();
  std::vector<double> voiced_f0, voiced_db;
  const std::vector<double> db = frame_db(samples, n);
  for (std::size_t t = 0; t < n; ++t)
    if (f0[t] > 0) voiced_f0.push_back(f0[t]), voiced_db.push_back(db[t]);
  if (voiced_f0.size() < 20) return out;  // under 0.2 s of voice: no prosody to follow
  const double speaker = median(voiced_f0), loud = median(voiced_db);

  // Semitones above the speaker's median, a 5-frame median over voiced neighbours (drops
  // the tracker's isolated octave jumps); NaN where unvoiced.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> st(n, nan);
  for (std::size_t t = 0; t < n; ++t) {
    if (!(f0[t] > 0)) continue;
    std::vector<double> near;
    for (std::size_t u = t >= 2 ? t - 2 : 0; u <= std::min(n - 1, t + 2); ++u)
      if (f0[u] > 0) near.push_back(12.0 * std::log2(f0[u] / speaker));
    st[t] = median(near);
  }
  struct Accent {
    std::size_t frame;
    double semitones;
  };
  std::vector<Accent> accents;
  for (std::size_t t = 0; t < n; ++t) {
    if (std::isnan(st[t]) || st[t] < kMinSemitones || st[t] > kMaxSemitones || db[t] < loud) continue;
    bool peak = true;
    for (std::size_t u = t >= kPeakRadius ? t - kPeakRadius : 0; peak && u <= std::min(n - 1, t + kPeakRadius); ++u)
      if (u != t && !std::isnan(st[u]) && (st[u] > st[t] || (st[u] == st[t] && u < t))) peak = false;
    if (peak) accents.push_back({t, st[t]});
  }
  // The most prominent accents first; each keeps the others kMinBrowInterval away.
  std::stable_sort(accents.begin(), accents.end(), [](const Accent& a, const Accent& b) { return a.semitones > b.semitones; });
  std::vector<Accent> kept;
  for (const Accent& a : accents) {
    const double ta = audio::frame_time(static_cast<int>(a.frame));
    if (std::none_of(kept.begin(), kept.end(), [&](const Accent& k) {
          return std::abs(audio::frame_time(static_cast<int>(k.frame)) - ta) < kMinBrowInterval;
        }))
      kept.push_back(a);
  }
  std::sort(kept.begin(), kept.end(), [](const Accent& a, const Accent& b) { return a.frame < b.frame; });
  SeededRandom random(options.seed ^ 0xb5ad4eceda1ce2a9ULL);  // its own stream: the eyes' draws stay as they were
  for (const Accent& a : kept) {
    const double keep = random.uniform(), scale = random.uniform();
    if (keep >= options.raise_share) continue;
    // A conversational raise is a part of the modelled full raise: more for a higher accent.
    const double height = std::clamp(0.3 + 0.1 * (a.semitones - kMinSemitones), 0.3, 0.8) * (0.8 + 0.4 * scale);
    out.push_back({audio::frame_time(static_cast<int>(a.frame)), std::min(height, 1.0)});
  }
  return out;
}

void add_brow_motion(scene::Animation& animation, std::span<const float> samples, const BrowMotionOptions& options) {
  if (!options.enabled || samples.empty()) return;
  const std::vector<BrowRaise> raises = brow_raises(samples, options);
  for (std::size_t f = 0; f < animation.frames.size(); ++f) {
    const double t = static_cast<double>(f) / animation.fps;
    double brow = 0;
    for (const BrowRaise& r : raises) brow = std::max(brow, raise_at(r, t));
    scene::EyeState& eyes = animation.frames[f].eyes;
    eyes.brow_raise_left = eyes.brow_raise_right = static_cast<float>(brow);
  }
  animation.has_eyes = true;
}

}  // namespace speechface::pipeline
