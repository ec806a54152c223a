#include "drogue/pipeline/realtime.h"

#include <chrono>
#include <exception>
#include <utility>

namespace drogue {

RealtimeSource::RealtimeSource(FrameSource& source, double play_fps)
    : source_(source), play_fps_(play_fps), reader_([this] { Read(); }) {}

RealtimeSource::~RealtimeSource() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  ready_.notify_all();
  reader_.join();
}

void RealtimeSource::Read() {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  for (int index = 0;; ++index) {
    Dataset::Frame frame;
    bool more = false;
    std::exception_ptr error;
    try {
      more = source_.Next(frame);
    } catch (...) {
      error = std::current_exception();
    }
    if (more && play_fps_ > 0) {
      std::this_thread::sleep_until(
          start + std::chrono::duration_cast<Clock::duration>(
                      std::chrono::duration<double>(index / play_fps_)));
    }
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!more || stopping_) {
      error_ = error;
      ended_ = true;
      ready_.notify_all();
      return;
    }
    frame.captured = Clock::now();
    if (newest_) ++dropped_;
    newest_ = std::move(frame);
    ready_.notify_all();
  }
}

bool RealtimeSource::Next(Dataset::Frame& frame) {
  std::unique_lock<std::mutex> lock(mutex_);
  ready_.wait(lock, [this] { return newest_.has_value() || ended_; });
  if (!newest_) {
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
    return false;
  }
  frame = std::move(*newest_);
  newest_.reset();
  return true;
}

int RealtimeSource::dropped() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return dropped_;
}

}  // namespace drogue
