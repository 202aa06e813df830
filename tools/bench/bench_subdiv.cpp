// Subdivision benchmarks on the MakeHuman head region (../shared/data/makehuman/base.obj,
// body faces above y = 6.0): the one-off refinement (topology, stencil table, UVs,
// adjacency) and the per-frame CPU work (stencils, normals), at levels 2 and 3.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <optional>

#include "rig/mesh.h"
#include "subdiv/subdiv.h"

namespace {
using namespace speechface;

// The head cage, read once; empty when the shared data folder is missing.
const std::optional<rig::Mesh>& head_cage() {
  static const std::optional<rig::Mesh> cage = []() -> std::optional<rig::Mesh> {
    const char* env = std::getenv("SPEECHFACE_SHARED");
    const std::filesystem::path obj =
        std::filesystem::path(env ? env : "../shared") / "data" / "makehuman" / "base.obj";
    if (!std::filesystem::exists(obj)) return std::nullopt;
    const std::vector<std::string> body = {"body"};
    return rig::extract_groups(rig::read_obj(obj), body,
                               [](const Eigen::Vector3f& p) { return p.y() > 6.0f; })
        .mesh;
  }();
  return cage;
}

void set_counters(benchmark::State& state, const subdiv::Refined& r) {
  state.counters["control_vertices"] = r.control_vertices;
  state.counters["refined_vertices"] = r.refined_vertices;
  state.counters["triangles"] = static_cast<double>(r.triangles.size() / 3);
  state.counters["stencil_entries"] = static_cast<double>(r.stencil_indices.size());
}

void BM_Refine(benchmark::State& state) {
  const auto& cage = head_cage();
  if (!cage) return state.SkipWithError("../shared/data/makehuman/base.obj is missing");
  const int level = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(subdiv::refine(*cage, level));
  set_counters(state, subdiv::refine(*cage, level));
}
BENCHMARK(BM_Refine)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);

// The per-frame reference path: Far::StencilTable::UpdateValues.
void BM_ApplyStencilsCpu(benchmark::State& state) {
  const auto& cage = head_cage();
  if (!cage) return state.SkipWithError("../shared/data/makehuman/base.obj is missing");
  const subdiv::Refined r = subdiv::refine(*cage, static_cast<int>(state.range(0)));
  std::vector<Eigen::Vector3f> out(static_cast<std::size_t>(r.refined_vertices));
  for (auto _ : state) {
    subdiv::apply_stencils_cpu(r, cage->positions, out);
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
  const subdiv::Refined r = subdiv::refine(*cage, static_cast<int>(state.range(0)));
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
  const subdiv::Refined r = subdiv::refine(*cage, static_cast<int>(state.range(0)));
  std::vector<Eigen::Vector3f> positions(static_cast<std::size_t>(r.refined_vertices)),
      normals(positions.size());
  subdiv::apply_stencils_cpu(r, cage->positions, positions);
  for (auto _ : state) {
    subdiv::gather_normals_cpu(r, positions, normals);
    benchmark::ClobberMemory();
  }
  set_counters(state, r);
}
BENCHMARK(BM_GatherNormalsCpu)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);
}  // namespace

BENCHMARK_MAIN();
