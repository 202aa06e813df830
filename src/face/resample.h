// Changing the frame rate of a parameter or marker track WITHOUT aliasing: a Blackman-
// windowed sinc low-pass whose cutoff lies below the lower of the two Nyquist rates, evaluated
// at every output time (docs/face-model.md). Used 100 Hz -> video fps, and markers -> 100 Hz.
#pragma once
#include <Eigen/Core>

namespace speechface::face {

struct ResampleOptions {
  double cutoff_fraction = 0.8;  // cutoff = this x min(input, output) Nyquist
  int lobes = 4;                 // kernel half-width in sinc zero crossings
  double output_start_s = 0;     // time of output frame 0 on the input's clock (input frame 0 = 0 s)
  long output_frames = -1;       // >= 0: exactly this many (e.g. the feature frame count); the
                                 // ends hold the edge values where the input does not reach
};

// rows = frames at in_rate; returns frames at out_rate, output frame j at time
// output_start_s + j / out_rate (input frame i at i / in_rate). By default as many frames as
// fit without passing the last input time.
// Beyond the ends the track is continued by point reflection, so constants and straight
// lines are kept exactly up to the last frame.
Eigen::MatrixXd resample(const Eigen::MatrixXd& frames, double in_rate, double out_rate,
                         const ResampleOptions& options = {});

}  // namespace speechface::face
