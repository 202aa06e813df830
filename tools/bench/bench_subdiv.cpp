// Subdivision benchmarks on the MakeHuman head region (../shared/data/makehuman/base.obj,
// body faces above y = 6.0): the one-off refinement (topology, stencil table, UVs,
// adjacency) and the per-frame CPU work (stencils, normals), at levels 2 and 3.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <optional>

#include "head/mesh.h"
#include "head/subdiv.h"

namespace {
using namespace speechface;

// The head cage, read once; empty when the shared data folder is missing.
const std::optional<head::Mesh>& head_cage() {
  static const std::optional<head::Mesh> cage = []() -> std::optional<head::Mesh> {
    const char* env = std::getenv("SPEECHFACE_SHARED");
    const std::filesystem::path obj =
        std::filesystem::path(env ? env : "../shared") / "data" / "makehuman" / "base.obj";
    if (!std::filesystem::exists(obj)) return std::nullopt;
    const std::vector<std::string> body = {"body"};
    return head::extract_groups(head::read_obj(obj), body,
                               [](const Eigen::Vector3f& p) { return p.y() > 6.0f; })
        .mesh;
  }();
  return cage;
}

void set_counters(benchmark::State& state, const head::Refined& r) {
  state.counters["control_vertices"] = r.control_vertices;
  state.counters["refined_vertices"] = r.refined_vertices;
  state.counters["triangles"] = static_cast<double>(r.triangles.size() / 3);
  state.counters["stencil_entries"] = static_cast<double>(r.stencil_indices.size());
}

void BM_Refine(benchmark::State& state) {
  const auto& cage = head_cage();
  if (!cage) return state.SkipWithError("../shared/data/makehuman/base.obj is missing");
  const int level = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(head::refine(*cage, level));
  set_counters(state, head::refine(*cage, level));
}
BENCHMARK(BM_Refine)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);

// The per-frame reference path: Far::StencilTable::UpdateValues.
void BM_ApplyStencilsCpu(benchmark::State& state) {
  const auto& cage = head_cage();
  if (!cage) return state.SkipWithError("../shared/data/makehuman/base.obj is missing");
  const head::Refined r = head::refine(*cage, static_cast<int>(state.range(0)));
  std::vector<Eigen::Vector3f> out(static_cast<std::size_t>(r.refined_vertices));
  for (auto _ : state) {
    head::apply_stencils_cpu(r, cage->positions, out);
    benchmark::ClobberMemory();
  }
  set_counters(state, r);
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ApplyStencilsCpu)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);

// The same sums over the CSR arrays, the loop a compute shader runs per refined vertex.
void BM_ApplyStencilsCsr(benchmark::State& state) {
  const auto& cage = head_cage();
  if (!cage) return state.SkipWithError("../shared/data/makehuman/base.obj is missing");
  const head::Refined r = head::refine(*cage, static_cast<int>(state.range(0)));
  std::vector<Eigen::Vector3f> out(static_cast<std::size_t>(r.refined_vertices));
  for (auto _ : state) {
    for (std::size_t v = 0; v < out.size(); ++v) {
      Eigen::Vector3f sum = Eigen::Vector3f::Zero();
      for (auto k = r.stencil_offsets[v]; k < r.stencil_offsets[v + 1]; ++k)
        sum += r.stencil_weights[k] * cage->positions[r.stencil_indices[k]];
      out[v] = sum;
    }
    benchmark::ClobberMemory();
  }
  set_counters(state, r);
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ApplyStencilsCsr)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);
// The deterministic normal gather over the refined triangles (reference of the GPU pass).
void BM_GatherNormalsCpu(benchmark::State& state) {
  const auto& cage = head_cage();
  if (!cage) return state.SkipWithError("../shared/data/makehuman/base.obj is missing");
  const head::Refined r = head::refine(*cage, static_cast<int>(state.range(0)));
  std::vector<Eigen::Vector3f> positions(static_cast<std::size_t>(r.refined_vertices)),
      normals(positions.size());
  head::apply_stencils_cpu(r, cage->positions, positions);
  for (auto _ : state) {
    head::gather_normals_cpu(r, positions, normals);
    benchmark::ClobberMemory();
  }
  set_counters(state, r);
}
BENCHMARK(BM_GatherNormalsCpu)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);
}  // namespace

BENCHMARK_MAIN();
