// Brow raises that follow the speech's prosody: the eyebrows lift on pitch accents (F0
// peaks on loud syllables), as a speaker's brows do on many emphasised words (Cave et al.
// 1996: rapid brow raises went with 71 % of F0 rises on focused words; Granstrom & House
// 2005). Seeded and deterministic like the eyes (pipeline/eye_motion.h): which accents get
// a raise and how high. Both brows move together (channels brow_raise_left / _right).
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "scene/animation.h"

namespace speechface::pipeline {

struct BrowMotionOptions {
  bool enabled = true;
  std::uint64_t seed = 1;
  double raise_share = 0.6;  // of the accents found, the share that get a raise
};

// One raise: up over kBrowRise s to `height` (0..1 of the rig's brow-raise shapes) at the
// accent, held kBrowHold s, down over kBrowFall s (raises last ~0.3-0.6 s: Cave et al.).
inline constexpr double kBrowRise = 0.15, kBrowHold = 0.1, kBrowFall = 0.35;
// Accents closer than this keep only the more prominent one: brows that twitch on every
// syllable read as nervous, not emphatic.
inline constexpr double kMinBrowInterval = 1.0;

struct BrowRaise {
  double peak_s = 0;  // the accent: the F0 peak, seconds from the start
  double height = 0;
};

// The accents of 16 kHz `samples`: F0 peaks (audio/pitch.h, median-smoothed) at least 2
// semitones above the speaker's median and at most 9 (an octave error is not an accent),
// on frames at least as loud as the median voiced frame; then the seeded choice.
std::vector<BrowRaise> brow_raises(std::span<const float> samples, const BrowMotionOptions& options);

// Sets every frame's brow channels from the raises (has_eyes = true: the eye channels carry
// them); does nothing when !options.enabled or there are no samples.
void add_brow_motion(scene::Animation& animation, std::span<const float> samples, const BrowMotionOptions& options);

}  // namespace speechface::pipeline
