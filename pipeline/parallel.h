// Independent jobs on a few threads: the diagnosis's candidate refits and
// `mcswift footprint`'s images. Header only; no state.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <thread>
#include <vector>

namespace mcswift::pipeline {

// Runs run(0) ... run(jobs - 1) on `threads` threads (the calling one
// among them), each job once, in no set order. An exception a job throws
// does not escape its thread: after every thread has joined, the one of the
// lowest-numbered job that threw is rethrown, so the caller's handlers see
// it as they would without threads.
inline void Parallel(std::size_t jobs, int threads, const std::function<void(std::size_t)>& run) {
  std::vector<std::exception_ptr> thrown(jobs);
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (std::size_t j; (j = next++) < jobs;) {
      try {
        run(j);
      } catch (...) {
        thrown[j] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  const std::size_t workers = std::min<std::size_t>(jobs, static_cast<std::size_t>(std::max(1, threads)));
  for (std::size_t t = 1; t < workers; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : thrown)
    if (e) std::rethrow_exception(e);
}

}  // namespace mcswift::pipeline
