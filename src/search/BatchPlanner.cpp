#include "skyplan/search/BatchPlanner.h"

#include "skyplan/search/GridSearch.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

namespace skyplan {

unsigned batchThreads(unsigned requested, std::size_t queries) {
  unsigned n = requested != 0 ? requested : std::max(1u, std::thread::hardware_concurrency());
  if (queries < n) n = static_cast<unsigned>(std::max<std::size_t>(queries, 1));
  return n;
}

std::vector<SearchResult> planMany(const VoxelGrid& grid, const std::vector<PlanQuery>& queries,
                                   const BatchOptions& options, const DistanceField* clearance) {
  options.params.validate();
  std::vector<SearchResult> results(queries.size());
  if (queries.empty()) return results;

  // Workers take the next query index from one counter (dynamic balance: queries differ in cost
  // by orders of magnitude), and write only their own result slots.
  std::atomic<std::size_t> next{0};
  std::size_t finished = 0;
  std::mutex progress_mutex;
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto worker = [&] {
    try {
      GridSearch search(grid, clearance);
      for (std::size_t i = next.fetch_add(1); i < queries.size(); i = next.fetch_add(1)) {
        results[i] = search.plan(queries[i].start, queries[i].goal, options.params, options.limits);
        if (options.progress) {
          const std::lock_guard<std::mutex> lock(progress_mutex);
          options.progress(++finished, queries.size());
        }
      }
    } catch (...) {
      // Only allocation failures reach here (plan() reports bad queries in its status): stop
      // handing out queries and rethrow in the caller.
      const std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      next.store(queries.size());
    }
  };
  const unsigned n = batchThreads(options.threads, queries.size());
  std::vector<std::thread> pool;
  pool.reserve(n - 1);
  for (unsigned t = 1; t < n; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  return results;
}

}  // namespace skyplan
