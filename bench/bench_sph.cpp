// Google Benchmark micro-benchmarks: neighbour search (binning and reordering), the density
// pass, the force pass and the Verlet scheme's fused pass, and a step of either integrator, at 20 000 and 320 000 particles (the dambreak-2d case at dx and
// dx/4). Run: build/release/boomsph_bench. Rates are reported as particles per second.
#include <benchmark/benchmark.h>

#include <string>

#include "io/case_file.hpp"
#include "core/passes.hpp"
#include "flume/simulation.hpp"

namespace {
boomsph::Simulation make(double dx, const std::string& scheme = "verlet") {
  const std::string path = std::string(BOOMSPH_SOURCE_DIR) + "/cases/bench/dambreak-2d.toml";
  return boomsph::Simulation(boomsph::load_case(path, {"resolution.dx=" + std::to_string(dx), "time.scheme=" + scheme}));
}
double dx_for(int64_t n) { return n >= 300000 ? 0.0025 : 0.01; }

void BM_Step(benchmark::State& st) {
  auto sim = make(dx_for(st.range(0)));
  sim.step();
  for (auto _ : st) sim.step();
  st.SetItemsProcessed(st.iterations() * static_cast<int64_t>(sim.fluid_count()));
}
// the default integrator (two passes a step) on the same case
void BM_StepPositionVerlet(benchmark::State& st) {
  auto sim = make(dx_for(st.range(0)), "position_verlet");
  sim.step();
  for (auto _ : st) sim.step();
  st.SetItemsProcessed(st.iterations() * static_cast<int64_t>(sim.fluid_count()));
}
void BM_NeighbourSearch(benchmark::State& st) {
  auto sim = make(dx_for(st.range(0)));
  sim.step();
  for (auto _ : st) boomsph::neighbour_search(sim.system());
  st.SetItemsProcessed(st.iterations() * static_cast<int64_t>(sim.particles().size()));
}
void BM_DensityPass(benchmark::State& st) {
  auto sim = make(dx_for(st.range(0)));
  sim.step();
  for (auto _ : st) boomsph::density_rates(sim.system());
  st.SetItemsProcessed(st.iterations() * static_cast<int64_t>(sim.particles().size()));
}
void BM_ForcePass(benchmark::State& st) {
  auto sim = make(dx_for(st.range(0)));
  sim.step();
  for (auto _ : st) boomsph::compute_rates(sim.system());
  st.SetItemsProcessed(st.iterations() * static_cast<int64_t>(sim.particles().size()));
}
// the Verlet scheme's single pass (continuity and momentum together)
void BM_FusedPass(benchmark::State& st) {
  auto sim = make(dx_for(st.range(0)));
  sim.step();
  for (auto _ : st) boomsph::fused_rates(sim.system());
  st.SetItemsProcessed(st.iterations() * static_cast<int64_t>(sim.particles().size()));
}
}  // namespace

BENCHMARK(BM_Step)->Arg(20000)->Arg(320000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NeighbourSearch)->Arg(20000)->Arg(320000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DensityPass)->Arg(20000)->Arg(320000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ForcePass)->Arg(20000)->Arg(320000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FusedPass)->Arg(20000)->Arg(320000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StepPositionVerlet)->Arg(20000)->Arg(320000)->Unit(benchmark::kMillisecond);
