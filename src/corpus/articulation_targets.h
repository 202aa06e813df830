// Per-phone articulatory targets and Cohen-Massaro dominance of the corpus model
// (docs/corpus-model.md has the table and its reasoning). Internal to the corpus module.
#pragma once
#include <string_view>

#include "corpus/articulation.h"

namespace speechface::corpus::detail {

// Where and how a phone is made: what the superposition model (articulation_ohman.cpp)
// reads to decide which parameters a consonant specifies.
enum class Place {
  vowel, silence, pause, bilabial, labiodental, dental, alveolar, sibilant, postalveolar,
  velar, glottal, palatal, rhotic, labial_glide, weak
};

struct PhoneGesture {
  Place place = Place::vowel;
  Articulation target;      // where the phone drives each parameter
  Articulation dominance;   // how strongly (alpha of the dominance function), per parameter
  // A diphthong's second target; the phone's time is split between the two.
  bool has_second = false;
  Articulation second;
  double rate_before = 20;  // 1/s: how fast the dominance decays before the centre (anticipation)
  double rate_after = 25;   // 1/s: ... and after it (carry-over)
  bool plateau = false;     // silences: full dominance over their whole span
};

// Throws Error for a phone outside phone_set(language).
const PhoneGesture& phone_gesture(Language language, std::string_view phone);

}  // namespace speechface::corpus::detail
