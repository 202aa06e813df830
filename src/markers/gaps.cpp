#include "markers/gaps.h"

#include <optional>

namespace speechface::markers {

std::vector<Gap> find_gaps(const MarkerData& data) {
  std::vector<Gap> gaps;
  for (int m = 0; m < data.marker_count(); ++m) {
    for (int f = 0; f < data.frames;) {
      if (data.valid(f, m)) {
        ++f;
        continue;
      }
      const int start = f;
      while (f < data.frames && !data.valid(f, m)) ++f;
      gaps.push_back({m, start, f - start, start == 0 || f == data.frames});
    }
  }
  return gaps;
}

namespace {

// The marker's velocity (per frame) at the seen frame `f`, looking away from the gap
// (`outward` = -1 before it, +1 after it): the second-order one-sided difference when two
// more frames are seen, the first-order one with one, else nothing.
std::optional<Eigen::Vector3d> velocity(const MarkerData& data, int m, int f, int outward) {
  const auto seen = [&](int g) { return g >= 0 && g < data.frames && data.valid(g, m); };
  const int f1 = f + outward;
  const int f2 = f + 2 * outward;
  if (!seen(f1)) return std::nullopt;
  const Eigen::Vector3d away = seen(f2) ? Eigen::Vector3d((3 * data.at(f, m) - 4 * data.at(f1, m) + data.at(f2, m)) / 2)
                                        : Eigen::Vector3d(data.at(f, m) - data.at(f1, m));
  return -outward * away;
}

// Cubic Hermite between the seen frames a = start - 1 and b = start + length with the
// marker's velocity there as tangents (the chord where it is unknown): the filled path
// joins the recorded one smoothly (C1) instead of with the kinks of a straight line.
void fill_one(MarkerData& data, const Gap& gap) {
  const int a = gap.start - 1;
  const int b = gap.start + gap.length;
  const int m = gap.marker;
  const double span = b - a;  // frames
  const Eigen::Vector3d pa = data.at(a, m);
  const Eigen::Vector3d pb = data.at(b, m);
  const Eigen::Vector3d chord = (pb - pa) / span;
  const Eigen::Vector3d va = velocity(data, m, a, -1).value_or(chord);
  const Eigen::Vector3d vb = velocity(data, m, b, +1).value_or(chord);
  for (int f = gap.start; f < b; ++f) {
    const double t = (f - a) / span;
    const double t2 = t * t;
    const double t3 = t2 * t;
    const double h00 = 2 * t3 - 3 * t2 + 1;
    const double h10 = t3 - 2 * t2 + t;
    const double h01 = -2 * t3 + 3 * t2;
    const double h11 = t3 - t2;
    data.at(f, m) = h00 * pa + h10 * span * va + h01 * pb + h11 * span * vb;
  }
}

}  // namespace

GapReport fill_gaps(MarkerData& data, int max_gap_frames) {
  GapReport report;
  for (const Gap& gap : find_gaps(data)) {
    if (gap.at_edge || gap.length > max_gap_frames) {
      report.unfilled.push_back(gap);
      continue;
    }
    fill_one(data, gap);
    ++report.filled_gaps;
    report.filled_frames += gap.length;
  }
  return report;
}

}  // namespace speechface::markers
