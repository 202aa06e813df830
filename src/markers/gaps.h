// Gaps: frames where a marker was not seen (NaN). Short gaps between two seen frames
// are filled by cubic Hermite interpolation; long gaps and gaps that touch the start or
// end of the take are reported and left as NaN (docs/marker-formats.md).
#pragma once
#include <vector>

#include "markers/markers.h"

namespace speechface::markers {

struct Gap {
  int marker = 0;
  int start = 0;   // frame index from 0 (the file's frame number is first_frame + start)
  int length = 0;  // frames
  bool at_edge = false;  // touches the first or last frame: nothing to interpolate from
};

struct GapReport {
  int filled_gaps = 0;
  int filled_frames = 0;
  std::vector<Gap> unfilled;  // in marker order, then frame order
};

// Finds every gap (in `data`'s marker order) without changing anything.
std::vector<Gap> find_gaps(const MarkerData& data);

// Fills gaps of at most `max_gap_frames` frames that have a seen frame on both sides.
GapReport fill_gaps(MarkerData& data, int max_gap_frames);

}  // namespace speechface::markers
