// Google Benchmark micro-benchmarks of the solver's parts: the neighbour search (binning,
// reordering and the list), each pair pass and a whole step, on the paper's fig5-u07 (the full
// model: new cubic kernel with correction, Smagorinsky stress, two passes a step) and on the
// dambreak-2d speed case (Wendland, one fused pass a step), at their own resolution and at a
// quarter of it. Run: build/release/boomsph_bench. Rates are fluid particles per second.
#include <benchmark/benchmark.h>

#include <string>

#include "core/pair_passes.hpp"
#include "core/passes.hpp"
#include "flume/simulation.hpp"
#include "io/case_file.hpp"

namespace {

using boomsph::Simulation;

std::string case_path(int which) {
  return std::string(BOOMSPH_SOURCE_DIR) + (which == 0 ? "/cases/paper/fig5-u07.toml" : "/cases/bench/dambreak-2d.toml");
}

// which: 0 fig5-u07, 1 dambreak-2d; fine: at a quarter of the case's spacing
Simulation make(int which, bool fine) {
  std::vector<std::string> sets;
  if (fine) sets.push_back(which == 0 ? "resolution.dx=0.01175" : "resolution.dx=0.0025");
  Simulation sim(boomsph::load_case(case_path(which), sets));
  for (int i = 0; i < 3; ++i) sim.step();
  return sim;
}

void rate(benchmark::State& st, const Simulation& sim) {
  st.SetItemsProcessed(st.iterations() * static_cast<int64_t>(sim.fluid_count()));
  st.SetLabel(boomsph::pair_simd_target());
}

void BM_Step(benchmark::State& st) {
  auto sim = make(static_cast<int>(st.range(0)), st.range(1) != 0);
  for (auto _ : st) sim.step();
  rate(st, sim);
}
void BM_NeighbourSearch(benchmark::State& st) {
  auto sim = make(static_cast<int>(st.range(0)), st.range(1) != 0);
  for (auto _ : st) boomsph::neighbour_search(sim.system());
  rate(st, sim);
}
void BM_DensityPass(benchmark::State& st) {
  auto sim = make(static_cast<int>(st.range(0)), st.range(1) != 0);
  for (auto _ : st) boomsph::density_rates(sim.system());
  rate(st, sim);
}
void BM_WallPass(benchmark::State& st) {
  auto sim = make(static_cast<int>(st.range(0)), st.range(1) != 0);
  for (auto _ : st) boomsph::wall_pressures(sim.system());
  rate(st, sim);
}
void BM_ForcePass(benchmark::State& st) {
  auto sim = make(static_cast<int>(st.range(0)), st.range(1) != 0);
  for (auto _ : st) boomsph::compute_rates(sim.system());
  rate(st, sim);
}
void BM_FusedPass(benchmark::State& st) {
  auto sim = make(1, st.range(0) != 0);
  for (auto _ : st) boomsph::fused_rates(sim.system());
  rate(st, sim);
}

}  // namespace

// Args: {case (0 fig5-u07, 1 dambreak-2d), fine (0, 1)}
BENCHMARK(BM_Step)->Args({0, 0})->Args({1, 0})->Args({0, 1})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NeighbourSearch)->Args({0, 0})->Args({1, 0})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DensityPass)->Args({0, 0})->Args({0, 1})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WallPass)->Args({0, 0})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ForcePass)->Args({0, 0})->Args({0, 1})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FusedPass)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
