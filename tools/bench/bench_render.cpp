// Render-stage benchmarks on the machine's Vulkan device.
#include <benchmark/benchmark.h>

#include "render/exr.h"
#include "render/test_scene.h"

namespace {
using namespace speechface;

void BM_TestSceneRender(benchmark::State& state) {
  vk::Context ctx;
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(render::render_test_scene(ctx, w, h));
  state.SetLabel(ctx.info().name);
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TestSceneRender)->Args({1280, 720})->Unit(benchmark::kMillisecond);

void BM_ExrEncode(benchmark::State& state) {
  vk::Context ctx;
  render::Image image = render::render_test_scene(ctx, 1280, 720);
  const auto path = std::filesystem::temp_directory_path() / "speechface-bench.exr";
  for (auto _ : state) render::write_exr(path, image);
  std::filesystem::remove(path);
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ExrEncode)->Unit(benchmark::kMillisecond);
}  // namespace

BENCHMARK_MAIN();
