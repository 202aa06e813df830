// The phones of an utterance as timed articulatory gestures, shared by the two
// coarticulation models (articulation.cpp: Cohen-Massaro dominance; articulation_ohman.cpp:
// Ohman's vowel-to-vowel superposition). Internal to the corpus module.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "corpus/articulation.h"
#include "corpus/articulation_targets.h"

namespace speechface::corpus::detail {

// The six parameters as an array, for the blending loops.
constexpr int kParams = 6;
inline std::array<double, kParams> as_array(const Articulation& a) {
  return {a.jaw, a.lip_gap_mm, a.spread, a.round, a.labiodental, a.puff};
}
inline Articulation from_array(const std::array<double, kParams>& v) { return {v[0], v[1], v[2], v[3], v[4], v[5]}; }

// One target in time: a phone (or half of a diphthong) with its dominance shape.
struct Gesture {
  Place place = Place::vowel;
  double start = 0, end = 0;  // the phone's span, seconds (a diphthong's halves share it)
  double centre = 0;          // seconds
  double half_width = 0;      // plateau half-width (silences), 0 for phones
  std::array<double, kParams> target{};
  std::array<double, kParams> alpha{};
  double rate_before = 0;
  double rate_after = 0;
};

// Phones (sample ranges at `sample_rate`) -> gestures in time order. Unknown phones throw.
std::vector<Gesture> gestures_of(Language language, const std::vector<TimedPhone>& phones, int sample_rate);

// Token-to-token variation of targets and timing, drawn from `seed`.
void vary(std::vector<Gesture>& gestures, const TokenVariation& variation, uint64_t seed);

// Ohman's model at `times` (seconds, ascending).
std::vector<Articulation> superpose_ohman(const std::vector<Gesture>& gestures, const std::vector<double>& times);

}  // namespace speechface::corpus::detail
