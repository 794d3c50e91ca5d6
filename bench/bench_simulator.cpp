// Simulator runtime (not a metric; no size sweep): one full revolution of a street for the HDL-64E-like
// (64 x 2048 rays) and Waymo-like (64 x 2650) sensors, and the street generator alone.
//   BM_simulate/hdl64, BM_simulate/waymo64, BM_make_street

#include <benchmark/benchmark.h>

#include "pcdist/lidar/simulator.hpp"

namespace {

using namespace pcdist::lidar;

void BM_simulate(benchmark::State& state, SensorModel (*make_sensor)()) {
  const SensorModel sensor = make_sensor();
  const Scene scene = make_street(1);
  std::size_t points = 0;
  for (auto _ : state) {
    const Scan scan = simulate(sensor, scene, {.seed = 1});
    points = static_cast<std::size_t>(scan.points.rows());
    benchmark::DoNotOptimize(scan.points.data());
  }
  state.counters["rays"] = static_cast<double>(sensor.beams() * sensor.columns);
  state.counters["points"] = static_cast<double>(points);
  state.counters["shapes"] = static_cast<double>(scene.shapes.size());
  state.SetItemsProcessed(state.iterations() * sensor.beams() * sensor.columns);
}
BENCHMARK_CAPTURE(BM_simulate, hdl64, &hdl64_sensor)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_simulate, waymo64, &waymo64_sensor)->Unit(benchmark::kMillisecond);

void BM_make_street(benchmark::State& state) {
  std::uint64_t seed = 0;
  for (auto _ : state) benchmark::DoNotOptimize(make_street(++seed).shapes.size());
}
BENCHMARK(BM_make_street)->Unit(benchmark::kMicrosecond);

}  // namespace
