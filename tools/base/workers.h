#pragma once
// Work spread over threads: each worker gets its index and takes its own share (a stride, a
// shared counter); results go to slots of their own, so they do not depend on the thread
// count.

#include <functional>

namespace asmv {

/// Runs `work(t)` for t = 0 .. threads - 1 (at least one), t = 0 on the calling thread and
/// each other on a thread of its own (on the calling thread too, after t = 0, when no more
/// threads can be started), and returns when all have finished. An exception thrown by a
/// worker is rethrown then (the lowest t's, when several throw).
void RunWorkers(int threads, const std::function<void(int)>& work);

/// The thread count to use for `requested` (0: one per core) over `items` of work: at
/// least 1, at most `items` when there are any.
int WorkerCount(int requested, int items);

}  // namespace asmv
