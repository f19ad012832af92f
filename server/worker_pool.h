// A few threads that run posted tasks: the finishing work of generated motions (grounding,
// foot locking, projection, chunking and streaming), so that one long motion being finished
// does not hold back another request's stream, and the denoising thread never waits for it.
//
//   WorkerPool pool(/*threads=*/2);
//   pool.Post([=] { StreamMotion(...); });
//
// Tasks start in the order posted; with more than one thread they may finish in any order,
// so each task must carry everything one request needs (a request's messages stay in
// order because one task sends them all). Thread-safe: Post from any thread.
#ifndef SMD_SERVER_WORKER_POOL_H_
#define SMD_SERVER_WORKER_POOL_H_

#include <deque>
#include <functional>
#include <thread>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/synchronization/mutex.h"

namespace smd::server {

class WorkerPool {
 public:
  // REQUIRES: threads >= 1.
  explicit WorkerPool(int threads);
  ~WorkerPool();  // runs what is posted, then joins
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // `task` must not throw (one that does is logged and dropped, the pool goes on).
  void Post(std::function<void()> task);

 private:
  void Work();

  absl::Mutex mu_;
  absl::CondVar posted_;
  std::deque<std::function<void()>> tasks_ ABSL_GUARDED_BY(mu_);
  bool stopping_ ABSL_GUARDED_BY(mu_) = false;
  std::vector<std::thread> threads_;
};

}  // namespace smd::server

#endif  // SMD_SERVER_WORKER_POOL_H_
