#pragma once
// A deterministic parallel loop: task i's result may depend only on i and on data fixed before
// the loop, never on which thread runs it or in which order, so results are the same for any
// thread count. Exceptions are deterministic too: the one of the lowest failing index is rethrown
// (after every task has finished).
#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>
#include <vector>

namespace cdpm::detail {

template <typename Task>
void ParallelFor(int count, int threads, const Task& task) {
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(std::max(count, 0)));
  std::atomic<int> next{0};
  auto worker = [&]() {
    for (int i = next.fetch_add(1); i < count; i = next.fetch_add(1)) {
      try {
        task(i);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  const int extra = std::min(threads, count) - 1;
  std::vector<std::thread> pool;
  pool.reserve(std::max(extra, 0));
  for (int t = 0; t < extra; ++t) pool.emplace_back(worker);
  worker();
  for (auto& thread : pool) thread.join();
  for (const auto& error : errors) {
    if (error) std::rethrow_exception(error);
  }
}

}  // namespace cdpm::detail
