// The product's one way of spreading independent items over cores (feature extraction,
// alignments, decoding of many utterances): job(i) for every i in [0, count), each writing
// only its own outputs, so results do not depend on the thread count.
#pragma once
#include <cstddef>
#include <functional>

namespace speechface {

// threads <= 0: all cores. Every job runs even when some throw; the error of the lowest
// index is rethrown once all have stopped.
void parallel_for(std::size_t count, int threads, const std::function<void(std::size_t)>& job);

}  // namespace speechface
