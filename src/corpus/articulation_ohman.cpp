// Ohman's coarticulation model (Ohman 1966, "Coarticulation in VCV utterances"; 1967,
// "Numerical model of coarticulation"): the vowels make one smooth diphthongal movement
// from vowel to vowel, and each consonant is superposed on that carrier,
//   s(t) = v(t) + k(t) w_c [c - v(t)],
// with k(t) the consonant's activation in time and w_c how much it specifies each
// parameter. Where w_c is small the vowels show through the consonant (Keating 1988: a
// consonant unspecified for the lips leaves a wide "window", the lips interpolate from
// vowel to vowel). The result drives critically damped second-order articulators (task
// dynamics, Saltzman & Munhall 1989), so movements have inertia instead of the dominance
// model's instantaneous weights. Written from those papers, independently of the
// Cohen-Massaro blend in articulation.cpp; only the phones' targets are shared.
#include <algorithm>
#include <array>
#include <cmath>

#include "corpus/articulation_gestures.h"

namespace speechface::corpus::detail {

namespace {

constexpr double kPi = 3.141592653589793;

// How much a consonant of each place specifies jaw, lip gap, spread, round, labiodental
// and puff (1: its own target, 0: transparent). The last two are zero in every vowel, so
// a weight of 1 only lets the consonants that have them (/f v/, /p b/) show them.
// Values: the lips are fully specified only by labials; rounding by /w/, /r/ and the
// English postalveolars; the jaw is high for sibilants (Keating, Lindblom, Lubker & Kreiman
// 1994) and free for velars and /h/ (Keating 1988).
std::array<double, kParams> specification(Place place) {
  switch (place) {
    case Place::bilabial:     return {0.7, 1.0, 0.2, 0.2, 1, 1};
    case Place::labiodental:  return {0.7, 0.9, 0.3, 0.3, 1, 1};
    case Place::dental:       return {0.7, 0.3, 0.2, 0.2, 1, 1};
    case Place::alveolar:     return {0.6, 0.15, 0.1, 0.1, 1, 1};
    case Place::sibilant:     return {0.9, 0.5, 0.4, 0.2, 1, 1};
    case Place::postalveolar: return {0.8, 0.4, 0.8, 0.9, 1, 1};
    case Place::velar:        return {0.3, 0.05, 0.0, 0.0, 1, 1};
    case Place::glottal:      return {0.0, 0.0, 0.0, 0.0, 1, 1};
    case Place::palatal:      return {0.5, 0.3, 0.7, 0.3, 1, 1};
    case Place::rhotic:       return {0.3, 0.3, 0.6, 0.8, 1, 1};
    case Place::labial_glide: return {0.4, 0.8, 1.0, 1.0, 1, 1};
    case Place::weak:         return {0.2, 0.2, 0.1, 0.1, 1, 1};
    case Place::pause:        return {0.4, 0.4, 0.3, 0.3, 1, 1};
    case Place::vowel:
    case Place::silence:      break;
  }
  return {};
}

// Consonant activation k(t): rises (raised cosine) from `lead` before the phone to full at
// a quarter into it, holds, and falls to zero `lag` after it. Lip rounding is anticipated
// longest (protrusion starts 100-200 ms before a rounded sound: Bell-Berti & Harris 1982).
constexpr std::array<double, kParams> kLead = {0.06, 0.06, 0.06, 0.12, 0.06, 0.06};
constexpr double kLag = 0.04;

double ramp(double x) { return x <= 0 ? 0.0 : x >= 1 ? 1.0 : 0.5 - 0.5 * std::cos(kPi * x); }

double activation(const Gesture& c, int param, double t) {
  const double quarter = 0.25 * (c.end - c.start);
  const double rise_from = c.start - kLead[static_cast<size_t>(param)], full_at = c.start + quarter;
  const double hold_to = c.end - quarter, zero_at = c.end + kLag;
  if (t < full_at) return ramp((t - rise_from) / (full_at - rise_from));
  if (t <= hold_to) return 1.0;
  return 1.0 - ramp((t - hold_to) / (zero_at - hold_to));
}

// Articulator stiffness (rad/s) of the critically damped second-order system: a step is
// 90 % done after about 3.9 / omega (jaw ~150 ms, lips ~90 ms: Gracco 1988; Kuehn & Moll
// 1976 report lip closing movements of 80-120 ms and slower jaw lowering).
constexpr std::array<double, kParams> kOmega = {25, 45, 30, 25, 45, 40};

struct Anchor {
  double time;
  std::array<double, kParams> target;
};

// The vowel-to-vowel carrier: vowels (and diphthong halves) at their centres, silences at
// both edges of their span; half-cosine interpolation between neighbours.
std::vector<Anchor> carrier_anchors(const std::vector<Gesture>& gestures) {
  std::vector<Anchor> anchors;
  for (const Gesture& g : gestures) {
    if (g.place == Place::vowel) anchors.push_back({g.centre, g.target});
    if (g.place == Place::silence) {
      anchors.push_back({g.centre - g.half_width, g.target});
      anchors.push_back({g.centre + g.half_width, g.target});
    }
  }
  std::stable_sort(anchors.begin(), anchors.end(), [](const Anchor& a, const Anchor& b) { return a.time < b.time; });
  return anchors;
}

std::array<double, kParams> carrier_at(const std::vector<Anchor>& anchors, double t) {
  if (anchors.empty()) return {};
  if (t <= anchors.front().time) return anchors.front().target;
  if (t >= anchors.back().time) return anchors.back().target;
  const auto next = std::upper_bound(anchors.begin(), anchors.end(), t,
                                     [](double x, const Anchor& a) { return x < a.time; });
  const Anchor& b = *next;
  const Anchor& a = *(next - 1);
  const double s = b.time > a.time ? ramp((t - a.time) / (b.time - a.time)) : 1.0;
  std::array<double, kParams> v{};
  for (int k = 0; k < kParams; ++k) v[k] = a.target[k] + s * (b.target[k] - a.target[k]);
  return v;
}

}  // namespace

std::vector<Articulation> superpose_ohman(const std::vector<Gesture>& gestures, const std::vector<double>& times) {
  std::vector<Articulation> out;
  if (times.empty()) return out;
  const std::vector<Anchor> anchors = carrier_anchors(gestures);
  std::vector<const Gesture*> consonants;
  for (const Gesture& g : gestures)
    if (g.place != Place::vowel && g.place != Place::silence) consonants.push_back(&g);

  // The planned trajectory u(t) of one parameter: the carrier with the consonants
  // superposed in time order (a later consonant of a cluster acts on the earlier's result).
  auto planned = [&](int k, double t) {
    double u = carrier_at(anchors, t)[static_cast<size_t>(k)];
    for (const Gesture* c : consonants) {
      const double w = specification(c->place)[static_cast<size_t>(k)];
      if (w <= 0 || t < c->start - 0.2 || t > c->end + 0.2) continue;
      u += activation(*c, k, t) * w * (c->target[static_cast<size_t>(k)] - u);
    }
    return u;
  };

  // Critically damped articulators, x'' = omega^2 (u - x) - 2 omega x', integrated at 1 ms
  // (semi-implicit Euler: omega dt <= 0.045, well inside stability). The speaker plans
  // ahead: the system is driven with u(t + 2 / omega), its lag behind a ramp, so targets
  // are reached when they sound rather than 2 / omega late.
  constexpr double dt = 0.001;
  const double t0 = times.front() - 0.2, t1 = times.back();
  const auto steps = static_cast<size_t>(std::ceil((t1 - t0) / dt)) + 2;
  std::vector<std::array<double, kParams>> track(steps);
  for (int k = 0; k < kParams; ++k) {
    const double omega = kOmega[static_cast<size_t>(k)], lead = 2.0 / omega;
    double x = planned(k, t0 + lead), v = 0;
    for (size_t n = 0; n < steps; ++n) {
      track[n][static_cast<size_t>(k)] = x;
      const double u = planned(k, t0 + static_cast<double>(n) * dt + lead);
      v += dt * (omega * omega * (u - x) - 2.0 * omega * v);
      x += dt * v;
    }
  }
  out.reserve(times.size());
  for (double t : times) {
    const double pos = std::clamp((t - t0) / dt, 0.0, static_cast<double>(steps - 1));
    const auto n = std::min(static_cast<size_t>(pos), steps - 2);
    const double f = pos - static_cast<double>(n);
    std::array<double, kParams> a{};
    for (int k = 0; k < kParams; ++k) a[k] = (1 - f) * track[n][k] + f * track[n + 1][k];
    out.push_back(from_array(a));
  }
  return out;
}

}  // namespace speechface::corpus::detail
