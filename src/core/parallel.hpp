// Independent tasks on a few threads: the cases of a batch, the alternatives of an exploration,
// the pages of a dossier, the large-signal runs of a case.
// Each task writes only its own slot of the caller's results, so the results do not depend on
// the number of threads or their scheduling.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <thread>
#include <vector>

namespace hstcad {

/// Runs task(state, k) for every k in [0, n) on `jobs` threads, this one included (0: one per
/// core; never more than n), each thread with its own state from make_state() (a text measurer,
/// which is per thread). An exception of a task is kept; after every task has run, the one of
/// the smallest k is rethrown.
template <class MakeState, class Task>
void run_parallel(std::size_t n, unsigned jobs, const MakeState& make_state, const Task& task) {
  std::vector<std::exception_ptr> errors(n);
  std::atomic<std::size_t> next{0};
  const auto work = [&] {
    auto state = make_state();
    for (std::size_t k; (k = next++) < n;) {
      try {
        task(state, k);
      } catch (...) {
        errors[k] = std::current_exception();
      }
    }
  };
  const unsigned threads =
      std::max(1u, std::min<unsigned>(jobs ? jobs : std::thread::hardware_concurrency(),
                                      static_cast<unsigned>(std::min<std::size_t>(n, 1024))));
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

/// The same without a per-thread state.
inline void run_parallel(std::size_t n, unsigned jobs, const std::function<void(std::size_t)>& task) {
  run_parallel(
      n, jobs, [] { return 0; }, [&](int, std::size_t k) { task(k); });
}

}  // namespace hstcad
