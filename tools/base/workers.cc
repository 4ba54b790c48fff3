#include "tools/base/workers.h"

#include <algorithm>
#include <exception>
#include <thread>
#include <vector>

namespace asmv {

void RunWorkers(int threads, const std::function<void(int)>& work) {
  threads = std::max(threads, 1);
  std::vector<std::exception_ptr> errors(threads);
  const auto run = [&](int t) {
    try {
      work(t);
    } catch (...) {
      errors[t] = std::current_exception();
    }
  };
  std::vector<std::thread> others;
  others.reserve(threads - 1);
  int started = 1;
  try {
    for (; started < threads; ++started) others.emplace_back(run, started);
  } catch (...) {
    // No more threads to be had (std::system_error): the calling thread does their share.
  }
  run(0);
  for (int t = started; t < threads; ++t) run(t);
  for (std::thread& thread : others) thread.join();
  for (const std::exception_ptr& error : errors) {
    if (error) std::rethrow_exception(error);
  }
}

int WorkerCount(int requested, int items) {
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  return std::clamp(requested > 0 ? requested : cores, 1, std::max(1, items));
}

}  // namespace asmv
