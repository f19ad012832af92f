// A server-streaming reactor (gRPC callback API) that accepts messages from any thread and
// writes them one at a time, in order; Close() finishes the call after the queued messages.
// gRPC allows one outstanding write per stream, so everything else waits in the queue.
//
//   auto* writer = new QueuedWriter<v1::SpectralBasisChunk>();
//   writer->Send(chunk);                 // from any thread
//   writer->Close(grpc::Status::OK);     // once; gRPC deletes the writer after OnDone
//   return writer;                       // from the RPC handler
//
// Thread-safe. StartWrite and Finish are called outside mu_, because gRPC may run
// reactions (and OnDone, which deletes the writer) on other threads as soon as they are
// issued. Nothing may touch the writer after its Close: callers make Close their last call.
#ifndef SMD_SERVER_QUEUED_WRITER_H_
#define SMD_SERVER_QUEUED_WRITER_H_

#include <deque>
#include <functional>
#include <utility>

#include <grpcpp/grpcpp.h>

#include "absl/base/thread_annotations.h"
#include "absl/synchronization/mutex.h"

namespace smd::server {

template <typename T>
class QueuedWriter : public grpc::ServerWriteReactor<T> {
 public:
  // `on_close`, if given, sees the call's final status once (for metrics; it must not
  // block or call back into the writer).
  explicit QueuedWriter(std::function<void(const grpc::Status&)> on_close = nullptr)
      : on_close_(std::move(on_close)) {}

  // Queues `message`; dropped after Close or once the client has gone.
  void Send(T message) {
    T* next = nullptr;
    {
      absl::MutexLock lock(&mu_);
      if (closed_ || broken_) return;
      queue_.push_back(std::move(message));
      if (writing_) return;
      next = TakeNextLocked();
    }
    this->StartWrite(next);
  }

  // Finishes the call with `status` once the queued messages are written. Later calls
  // do nothing.
  void Close(const grpc::Status& status) {
    bool finish_now = false;
    {
      absl::MutexLock lock(&mu_);
      if (closed_) return;
      closed_ = true;
      status_ = status;
      finish_now = !writing_;
      // Under the lock: once it is released a write in flight may finish the call and
      // delete the writer; and the status is counted before the client can see it.
      if (on_close_) on_close_(status);
    }
    if (finish_now) this->Finish(status);
  }

  // `f` runs (on a gRPC thread) when the client cancels, its deadline passes, or its
  // connection breaks.
  void SetOnCancel(std::function<void()> f) {
    absl::MutexLock lock(&mu_);
    on_cancel_ = std::move(f);
  }

  void OnWriteDone(bool ok) override {
    T* next = nullptr;
    bool finish = false;
    grpc::Status status;
    {
      absl::MutexLock lock(&mu_);
      writing_ = false;
      if (!ok) {  // the client is gone: drop what is queued; Close still finishes the call
        broken_ = true;
        queue_.clear();
      }
      if (!queue_.empty()) {
        next = TakeNextLocked();
      } else if (closed_) {
        finish = true;
        status = status_;
      }
    }
    if (next != nullptr) {
      this->StartWrite(next);
    } else if (finish) {
      this->Finish(status);
    }
  }

  void OnCancel() override {
    std::function<void()> f;
    {
      absl::MutexLock lock(&mu_);
      f = on_cancel_;
    }
    if (f) f();
  }

  void OnDone() override { delete this; }

 private:
  // The next message to write, moved into current_.
  T* TakeNextLocked() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    writing_ = true;
    current_ = std::move(queue_.front());
    queue_.pop_front();
    return &current_;
  }

  const std::function<void(const grpc::Status&)> on_close_;

  absl::Mutex mu_;
  std::deque<T> queue_ ABSL_GUARDED_BY(mu_);
  T current_ ABSL_GUARDED_BY(mu_);  // the message being written (gRPC holds a pointer)
  bool writing_ ABSL_GUARDED_BY(mu_) = false;
  bool closed_ ABSL_GUARDED_BY(mu_) = false;
  bool broken_ ABSL_GUARDED_BY(mu_) = false;
  grpc::Status status_ ABSL_GUARDED_BY(mu_);
  std::function<void()> on_cancel_ ABSL_GUARDED_BY(mu_);
};

}  // namespace smd::server

#endif  // SMD_SERVER_QUEUED_WRITER_H_
