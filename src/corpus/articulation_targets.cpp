#include "corpus/articulation_targets.h"

#include <map>
#include <string>

#include "core/error.h"
#include "core/phones.h"

namespace speechface::corpus::detail {

namespace {

// Targets in the order jaw, lip gap (mm), spread, round, labiodental, puff.
Articulation at(double jaw, double gap, double spread, double round, double labio = 0, double puff = 0) {
  return {jaw, gap, spread, round, labio, puff};
}

// A vowel: it sets every parameter of the mouth (dominance 1); rounding is anticipated
// over a longer span than the rest (lip protrusion starts early).
PhoneGesture vowel(Articulation target) {
  PhoneGesture g;
  g.target = target;
  g.dominance = at(1, 1, 1, 1, 0.05, 0.05);
  g.rate_before = 15;
  g.rate_after = 20;
  return g;
}

PhoneGesture diphthong(Articulation first, Articulation second) {
  PhoneGesture g = vowel(first);
  g.has_second = true;
  g.second = second;
  return g;
}

// A consonant: `target` matters where `dominance` is high; where it is low the
// neighbouring vowels show through (the lips of /k/ in "key" vs "coo").
PhoneGesture consonant(Place place, Articulation target, Articulation dominance, double rate = 30) {
  PhoneGesture g;
  g.place = place;
  g.target = target;
  g.dominance = dominance;
  g.rate_before = rate;
  g.rate_after = rate;
  return g;
}

PhoneGesture silence(double gap) {
  PhoneGesture g;
  g.place = Place::silence;
  g.target = at(0, gap, 0, 0);
  g.dominance = at(2, 2, 2, 2, 2, 2);
  // Fast decay outside the pause: it holds the mouth closed, not the speech next to it.
  g.rate_before = 40;
  g.rate_after = 40;
  g.plateau = true;
  return g;
}

// Classes shared by both languages.
// Bilabial closure: the lips are driven past contact (-3 mm, pressed), with a dominance
// far above any neighbour, so they close at the phone's centre whatever the context; it
// decays fast (80/s) so the strong closure does not hold the next vowel's lips shut.
PhoneGesture bilabial(double puff, double spread = 0) {
  return consonant(Place::bilabial, at(0.15, -3, spread, 0, 0, puff), at(1, 40, 0.2, 0.2, 1, 3), 80);
}
PhoneGesture labiodental() { return consonant(Place::labiodental, at(0.15, 2, 0.1, 0, 1), at(1, 15, 0.2, 0.2, 15, 1), 60); }
PhoneGesture dental() { return consonant(Place::dental, at(0.2, 5, 0.3, 0), at(1, 2, 0.3, 0.2, 1, 1)); }
PhoneGesture alveolar() { return consonant(Place::alveolar, at(0.2, 5, 0.3, 0.1), at(0.8, 0.3, 0.2, 0.2, 1, 1)); }
PhoneGesture sibilant() { return consonant(Place::sibilant, at(0.12, 4, 0.5, 0.1), at(3, 1, 0.6, 0.2, 1, 1)); }
PhoneGesture postalveolar(double round) { return consonant(Place::postalveolar, at(0.15, 5, 0, round), at(2, 1, 2, 3, 1, 1)); }
PhoneGesture velar() { return consonant(Place::velar, at(0.3, 6, 0.2, 0.1), at(0.5, 0.15, 0.1, 0.1, 1, 1)); }
PhoneGesture glottal() { return consonant(Place::glottal, at(0.4, 8, 0.2, 0.1), at(0.1, 0.1, 0.05, 0.05, 1, 1)); }
PhoneGesture palatal(double spread) { return consonant(Place::palatal, at(0.2, 5, spread, 0), at(0.8, 1, 1, 0.5, 1, 1)); }
PhoneGesture rhotic() { return consonant(Place::rhotic, at(0.3, 6, 0, 0.6), at(0.6, 1, 1, 2, 1, 1)); }
PhoneGesture labial_glide(double round) { return consonant(Place::labial_glide, at(0.25, 3, 0, round), at(0.8, 5, 3, 8, 1, 1), 45); }
PhoneGesture weak(Articulation target) { return consonant(Place::weak, target, at(0.2, 0.3, 0.2, 0.2, 1, 1)); }

using Table = std::map<std::string, PhoneGesture, std::less<>>;

// The generated corpus's silence (a closed, resting mouth) and short pause, by the default
// names its corpus.toml lists.
void add_pauses(Table& t) {
  const PauseNames names;
  t[names.silence] = silence(0.3);
  t[names.short_pause] = consonant(Place::pause, at(0.1, 1, 0, 0), at(0.5, 0.5, 0.5, 0.5, 1, 1), 25);
}

Table english_table() {
  Table t;
  add_pauses(t);
  t["IY"] = vowel(at(0.20, 6, 0.9, 0));
  t["IH"] = vowel(at(0.30, 8, 0.6, 0));
  t["EH"] = vowel(at(0.50, 11, 0.5, 0));
  t["AE"] = vowel(at(0.75, 13, 0.5, 0));
  t["AA"] = vowel(at(0.90, 14, 0.1, 0));
  t["AO"] = vowel(at(0.70, 11, 0, 0.55));
  t["AH"] = vowel(at(0.55, 10, 0.15, 0));
  t["UH"] = vowel(at(0.35, 7, 0, 0.5));
  t["UW"] = vowel(at(0.25, 4, 0, 1));
  t["ER"] = vowel(at(0.35, 7, 0, 0.55));
  t["EY"] = diphthong(at(0.5, 11, 0.5, 0), at(0.2, 6, 0.8, 0));
  t["AY"] = diphthong(at(0.9, 14, 0.1, 0), at(0.25, 7, 0.8, 0));
  t["AW"] = diphthong(at(0.85, 14, 0.1, 0), at(0.3, 5, 0, 0.85));
  t["OY"] = diphthong(at(0.6, 10, 0, 0.75), at(0.25, 7, 0.7, 0));
  t["OW"] = diphthong(at(0.55, 9, 0, 0.6), at(0.3, 5, 0, 0.95));
  t["P"] = bilabial(1);
  t["B"] = bilabial(0.7);
  t["M"] = bilabial(0);
  t["F"] = labiodental();
  t["V"] = labiodental();
  t["TH"] = dental();
  t["DH"] = dental();
  for (const char* p : {"T", "D", "N", "L"}) t[p] = alveolar();
  t["S"] = sibilant();
  t["Z"] = sibilant();
  for (const char* p : {"SH", "ZH", "CH", "JH"}) t[p] = postalveolar(0.7);
  for (const char* p : {"K", "G", "NG"}) t[p] = velar();
  t["HH"] = glottal();
  t["R"] = rhotic();
  t["W"] = labial_glide(1);
  t["Y"] = palatal(0.6);
  return t;
}

Table japanese_table() {
  Table t;
  add_pauses(t);
  // Japanese /u/ is compressed rather than rounded; /o/ is rounded.
  const std::pair<const char*, Articulation> vowels[] = {
      {"a", at(0.85, 13, 0.2, 0)}, {"i", at(0.25, 6, 0.7, 0)}, {"u", at(0.3, 5, 0.2, 0.2)},
      {"e", at(0.5, 10, 0.5, 0)},  {"o", at(0.6, 9, 0, 0.6)}};
  for (const auto& [name, target] : vowels) {
    t[name] = vowel(target);
    t[std::string(name) + ":"] = vowel(target);
  }
  t["p"] = bilabial(1);
  t["b"] = bilabial(0.7);
  t["m"] = bilabial(0);
  t["py"] = bilabial(1, 0.4);
  t["by"] = bilabial(0.7, 0.4);
  t["my"] = bilabial(0, 0.4);
  // /f/ is the bilabial fricative: lips close to a slit, slightly rounded, no teeth contact.
  t["f"] = consonant(Place::bilabial, at(0.2, 1.5, 0, 0.3), at(1, 10, 0.5, 2, 1, 1), 60);
  for (const char* p : {"t", "d", "n", "r"}) t[p] = alveolar();
  for (const char* p : {"s", "z", "ts"}) t[p] = sibilant();
  for (const char* p : {"sh", "ch", "j"}) t[p] = postalveolar(0.35);
  for (const char* p : {"k", "g"}) t[p] = velar();
  for (const char* p : {"ky", "gy", "ny", "hy", "ry", "dy"}) t[p] = palatal(0.5);
  t["h"] = glottal();
  t["y"] = palatal(0.6);
  t["w"] = labial_glide(0.35);
  // The moraic nasal and the geminate take their shape from their neighbours.
  t["N"] = weak(at(0.25, 3, 0.2, 0.1));
  t["q"] = weak(at(0.2, 3, 0.2, 0.1));
  return t;
}

}  // namespace

const PhoneGesture& phone_gesture(Language language, std::string_view phone) {
  static const Table english = english_table();
  static const Table japanese = japanese_table();
  const Table& table = language == Language::english ? english : japanese;
  const auto it = table.find(phone);
  if (it == table.end())
    throw Error("the articulatory model has no phone '" + std::string(phone) + "' for language " +
                language_code(language));
  return it->second;
}

}  // namespace speechface::corpus::detail
