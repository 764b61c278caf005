#pragma once
// runOnThreads(n, fn): fn(0) .. fn(n - 1), fn(0) on the calling thread and the others on
// threads of their own, joined before it returns. An exception from any of them is rethrown
// here (the lowest index first), as it would be with one thread, instead of std::terminate.
// Callers keep their results deterministic by giving each index a fixed share of the work.
#include <exception>
#include <thread>
#include <vector>

namespace slider::core {

template <class Fn>
void runOnThreads(int n, Fn&& fn) {
  if (n <= 1) {
    fn(0);
    return;
  }
  std::vector<std::exception_ptr> failed(static_cast<std::size_t>(n));
  auto guarded = [&](int t) {
    try {
      fn(t);
    } catch (...) {
      failed[static_cast<std::size_t>(t)] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(n - 1));
  for (int t = 1; t < n; ++t) pool.emplace_back(guarded, t);
  guarded(0);
  for (auto& th : pool) th.join();
  for (const auto& e : failed)
    if (e) std::rethrow_exception(e);
}

}  // namespace slider::core
