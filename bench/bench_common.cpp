// Inputs and registration for pcdist_bench (see bench_common.hpp).
#include "bench_common.hpp"

#include <algorithm>
#include <map>
#include <mutex>
#include <random>

#include "pcdist/lidar/patches.hpp"
#include "pcdist/lidar/sensor.hpp"
#include "pcdist/lidar/simulator.hpp"

namespace pcdist::bench {

Cloud uniform_cloud(Eigen::Index n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  Cloud c(n, 3);
  for (Eigen::Index i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) c(i, k) = u(rng);
  return c;
}

namespace {

const lidar::Scan& street_scan() {
  static const lidar::Scan scan = lidar::simulate_street(lidar::hdl64_sensor(), 7);
  return scan;
}

std::pair<Cloud, Cloud> patch_pair(Eigen::Index n) {
  const lidar::Scan& scan = street_scan();
  const lidar::Patch p = lidar::extract_patch(scan.points, scan.ring, {.points = n, .seed = 7}, 0);
  const Cloud dropped = p.full.bottomRows(n);
  return {lidar::normalized(p.low, p), lidar::normalized(dropped, p)};
}

/// A seeded random subset of n rows of c (all of them, in order, when n >= its size).
Cloud subset(const Cloud& c, Eigen::Index n, std::uint64_t seed) {
  if (n >= c.rows()) return c;
  std::vector<Eigen::Index> rows(static_cast<std::size_t>(c.rows()));
  for (Eigen::Index i = 0; i < c.rows(); ++i) rows[i] = i;
  std::mt19937_64 rng(seed);
  for (Eigen::Index i = 0; i < n; ++i) std::swap(rows[i], rows[i + static_cast<Eigen::Index>(rng() % static_cast<std::uint64_t>(c.rows() - i))]);
  Cloud out(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) out.row(i) = c.row(rows[i]);
  return out;
}

std::pair<Cloud, Cloud> scan_pair(Eigen::Index n) {
  static const lidar::Scan a = lidar::simulate_street(lidar::hdl64_sensor(), 3);
  static const lidar::Scan b = lidar::simulate_street(lidar::hdl64_sensor(), 4);
  const Eigen::Index size = std::min({n, a.points.rows(), b.points.rows()});
  return {subset(a.points, size, 11), subset(b.points, size, 12)};
}

}  // namespace

const std::pair<Cloud, Cloud>& clouds(Input input, Eigen::Index n) {
  static std::mutex mutex;
  static std::map<std::pair<int, Eigen::Index>, std::pair<Cloud, Cloud>> cache;
  const std::lock_guard lock(mutex);
  const auto key = std::make_pair(static_cast<int>(input), n);
  auto it = cache.find(key);
  if (it == cache.end()) {
    auto pair = input == Input::random ? std::make_pair(uniform_cloud(n, 1), uniform_cloud(n, 2))
                : input == Input::patch    ? patch_pair(n)
                                           : scan_pair(n);
    it = cache.emplace(key, std::move(pair)).first;
  }
  return it->second;
}

std::vector<std::int64_t> sizes_up_to(std::int64_t max_n, std::int64_t min_n) {
  std::vector<std::int64_t> sizes;
  for (std::int64_t n = min_n; n <= max_n; n *= 2) sizes.push_back(n);
  return sizes;
}

void register_family(const Family& family) {
  for (const Input input : family.inputs) {
    for (const int threads : family.threads) {
      const std::string name =
          "BM_" + family.metric + "/" + input_name(input) + "/threads:" + std::to_string(threads);
      auto* b = benchmark::RegisterBenchmark(name.c_str(), [input, threads, body = family.body](benchmark::State& state) {
        const auto& [x, y] = clouds(input, static_cast<Eigen::Index>(state.range(0)));
        omp_set_num_threads(threads);
        body(state, x, y);
        omp_set_num_threads(1);
        state.SetComplexityN(state.range(0));
      });
      // Wall time drives the iteration count and is the headline; CPU time is the whole process's (all
      // OpenMP threads), so on a loaded machine the two can be told apart.
      b->ArgName("N")->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime()->Complexity();
      for (const auto n : family.sizes)
        if (threads == 1 || family.max_n_2_threads == 0 || n <= family.max_n_2_threads) b->Arg(n);
      if (family.repetitions > 0) b->Repetitions(family.repetitions);
    }
  }
}

}  // namespace pcdist::bench
