// Minimum generation error (MGE) training of the mapping tables (Wu & Wang, ICASSP 2006),
// beyond the paper. The ML tables hold per-context means of [static | delta | delta-delta];
// MLPG then smooths them, and the smoothed trajectory undershoots what the means were
// averaged from (a peak inside one state is averaged away, then smoothed again). MGE asks
// instead for the means whose MLPG trajectories come closest to the training trajectories.
// With the variances fixed, MLPG is linear in the means, so this is a least-squares problem
// per face parameter: one sparse SPD system over every table entry, with a ridge towards
// the ML means so that rarely seen contexts stay near their averages.
#pragma once
#include <vector>

#include "face/mapping.h"

namespace speechface::face {

struct GenerationTrainingOptions {
  // The ridge's weight per mean, in frames: a mean looked up by n frames is pulled towards
  // its ML value about as strongly as `ridge` frames of data pull it towards the recording.
  double ridge = 10.0;
};

// Sets `generation_mean` of every entry of the `level` table that the utterances' frames
// look up (backoff frames that land on a coarser table use that table's generation means
// if it was trained first, else its ML means, and are held fixed). Train v, then sv, then
// psv. Silence frames under SilencePolicy::closed_mouth stay at the closed mouth.
void train_generation_means(MappingTables& tables, BackoffLevel level, const std::vector<AlignedUtterance>& utterances,
                            const GenerationTrainingOptions& options);

}  // namespace speechface::face
