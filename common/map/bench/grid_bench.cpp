// Micro-benchmark of the grid queries every consumer runs in its hot path: lineFree
// (viewpoint visibility, planner checks, topology edges) and raycast, on a 30 x 30 x 8 m
// window at 0.1 m with ~2 % occupied cells, slid off the origin so the ring buffer wraps.
//   grid_bench [--benchmark_out=bench_results/grid_bench.json --benchmark_out_format=json]
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "slider/map/occupancy_grid.h"

namespace {

using slider::map::Vec3;
using slider::map::Vec3i;
using slider::map::OccupancyGrid;

struct Scene {
  OccupancyGrid grid{0.1, Vec3i(301, 301, 81), Vec3i(0, 0, 20), 0.3};
  std::vector<std::pair<Vec3, Vec3>> segments;
  Scene() {
    grid.slideTo(Vec3i(137, -211, 20));  // wrap the ring buffer on every axis
    std::mt19937 rng(7);
    const Vec3 c = grid.index().cellCenter(Vec3i(137, -211, 20));
    std::uniform_real_distribution<double> ux(-15.0, 15.0), uz(-3.9, 3.9);
    for (int k = 0; k < 40000; ++k) grid.setOccupied(grid.index().toGlobal(c + Vec3(ux(rng), ux(rng), uz(rng))));
    std::uniform_real_distribution<double> u(-10.0, 10.0), dir(-1.0, 1.0);
    for (int k = 0; k < 4096; ++k) {
      const Vec3 a = c + Vec3(u(rng), u(rng), 0.3 * uz(rng));
      Vec3 d(dir(rng), dir(rng), 0.3 * dir(rng));
      segments.emplace_back(a, a + 5.0 * d.normalized());
    }
  }
};

const Scene& scene() {
  static const Scene s;
  return s;
}

void BM_LineFree(benchmark::State& state) {
  const Scene& s = scene();
  const bool inflated = state.range(0) != 0;
  std::size_t i = 0, free = 0;
  for (auto _ : state) {
    const auto& [a, b] = s.segments[i++ & 4095];
    free += s.grid.lineFree(a, b, inflated) ? 1 : 0;
  }
  benchmark::DoNotOptimize(free);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_LineFree)->Arg(0)->Arg(1);

void BM_Raycast(benchmark::State& state) {
  const Scene& s = scene();
  std::size_t i = 0, hits = 0;
  for (auto _ : state) {
    const auto& [a, b] = s.segments[i++ & 4095];
    hits += s.grid.raycast(a, b - a, 12.0, false).has_value() ? 1 : 0;
  }
  benchmark::DoNotOptimize(hits);
}
BENCHMARK(BM_Raycast);

}  // namespace

BENCHMARK_MAIN();
