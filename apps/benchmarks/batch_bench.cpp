// Benchmark of batch routing (planMany): fast-preset queries between random free points of
// data/city25.cfg, on 1 thread and on N threads in the same process; prints queries per second
// per core, the speed-up of N threads over one, and whether the results are identical. Targets:
// at least 1,000 queries per second per core, N = 2 at least 1.8 x one thread. Asserts nothing.
//
//   skyplan_batch_bench [--queries N] [--threads N] [--repeats R] [--data DIR]
#include "skyplan/config/ConfigFile.h"
#include "skyplan/config/Numbers.h"
#include "skyplan/map/UrbanMap.h"
#include "skyplan/search/BatchPlanner.h"
#include "skyplan/search/GridSearch.h"
#include "skyplan/source/MapSource.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

using namespace skyplan;

namespace {

using Clock = std::chrono::steady_clock;

std::vector<PlanQuery> randomQueries(const VoxelGrid& g, std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, g.size() - 1);
  auto freePoint = [&] {
    for (;;) {
      const std::size_t i = pick(rng);
      if (g.at(i) == Voxel::Free) return g.cellCenter(g.cellOf(i));
    }
  };
  std::vector<PlanQuery> out(n);
  for (PlanQuery& q : out) q = {freePoint(), freePoint()};
  return out;
}

bool same(const std::vector<SearchResult>& a, const std::vector<SearchResult>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].status != b[i].status || a[i].waypoints != b[i].waypoints ||
        a[i].expansions != b[i].expansions)
      return false;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::string data = SKYPLAN_DATA_DIR;
  std::size_t n = 4000;
  unsigned threads = 2;
  int repeats = 5;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--queries")) n = std::strtoul(argv[i + 1], nullptr, 10);
    else if (!std::strcmp(argv[i], "--threads")) threads = static_cast<unsigned>(std::atoi(argv[i + 1]));
    else if (!std::strcmp(argv[i], "--repeats")) repeats = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--data")) data = argv[i + 1];
    else {
      std::fprintf(stderr, "usage: skyplan_batch_bench [--queries N] [--threads N] [--repeats R] [--data DIR]\n");
      return 2;
    }
  }
  if (n == 0 || threads == 0 || repeats <= 0) {
    std::fprintf(stderr, "skyplan_batch_bench: --queries, --threads and --repeats must be > 0\n");
    return 2;
  }
  const ConfigFile cfg = ConfigFile::load(data + "/city25.cfg");
  const UrbanMap map = buildConfigMap(parseMapConfig(cfg), parseProblemConfig(cfg));
  const std::vector<PlanQuery> queries = randomQueries(map.grid, n, 2026);
  std::printf("batch routing on %s: %zu random free start/goal pairs, fast preset, %d repeats "
              "(median of the repeats; one repeat = the whole batch)\n",
              map.description.c_str(), n, repeats);

  auto runBatch = [&](unsigned t, std::vector<SearchResult>& results) {
    BatchOptions options;
    options.threads = t;
    std::vector<double> s;
    for (int r = 0; r < repeats; ++r) {
      const auto t0 = Clock::now();
      results = planMany(map.grid, queries, options);
      s.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    }
    return median(s);
  };
  std::vector<SearchResult> one, many;
  const double s1 = runBatch(1, one);
  const double sn = runBatch(threads, many);
  std::size_t solved = 0;
  for (const SearchResult& r : one) solved += r.solved();
  const double qps1 = static_cast<double>(n) / s1, qpsn = static_cast<double>(n) / sn;
  std::printf("  solved %zu of %zu\n", solved, n);
  std::printf("  1 thread:  %8.4f s, %8.0f queries/s (target >= 1000 per core)\n", s1, qps1);
  std::printf("  %u threads: %8.4f s, %8.0f queries/s, %.0f per thread\n", threads, sn, qpsn,
              qpsn / threads);
  std::printf("  speed-up %u threads / 1 thread: %.2f x (target >= 1.8 x for 2 threads on 2 cores)\n",
              threads, s1 / sn);
  std::printf("  results identical for 1 and %u threads: %s\n", threads, same(one, many) ? "yes" : "NO");
  return 0;
}
