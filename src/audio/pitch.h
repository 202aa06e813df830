// Fundamental frequency (F0) of speech, one value per 10 ms frame, by YIN (de Cheveigne &
// Kawahara 2002): the cumulative-mean-normalised difference function's first dip below a
// threshold is the period. What the face's prosody (brow raises) is read from.
#pragma once
#include <span>
#include <vector>

namespace speechface::audio {

struct PitchOptions {
  double min_hz = 60.0, max_hz = 400.0;  // adult speech, both sexes
  // YIN's absolute threshold on the normalised dip (its paper: 0.1-0.15). On an LJ Speech
  // clip against SPTK's RAPT: 0.15 voices 213 frames with 5 octave errors, 0.2 voices 263
  // with 14, 0.1 voices 155 with 1; callers smooth the contour, so 0.15.
  double threshold = 0.15;
  double silence_db = 40.0;              // frames this far below the loudest are unvoiced
};

// F0 in Hz of frame t (centred, like audio::frame_time, at 10 t + 16 ms) of 16 kHz `samples`;
// 0 where the frame is unvoiced or silent. As many frames as compute_features gives.
std::vector<double> track_pitch(std::span<const float> samples, const PitchOptions& options = {});

}  // namespace speechface::audio
