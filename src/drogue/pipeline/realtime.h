// `drogue track --realtime`: frames taken from a live source as they come, the ones that
// arrive while the pipeline is busy dropped, so that the latency stays bounded instead of a
// backlog growing.
#pragma once

#include <condition_variable>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

#include "drogue/pipeline/sequence.h"

namespace drogue {

// Reads `source` on a thread of its own and keeps only its newest frame: Next() hands out
// that frame (waiting for one), and every frame replaced before Next() took it is dropped.
// Each frame handed out carries `captured`, the time it was read, from which RunSequence
// measures its latency. With `play_fps` > 0 the reader paces the frames as a live camera at
// that rate would deliver them (frame i not before start + i / play_fps), so that a video
// file plays as if live; with 0 it reads as fast as the source delivers (a camera paces
// itself). Frame ids are the source's, so a drop shows as a gap. An exception of the source
// (an unreadable frame) ends the stream: Next() throws it once the frame before it is taken.
class RealtimeSource : public FrameSource {
 public:
  RealtimeSource(FrameSource& source, double play_fps);
  ~RealtimeSource() override;
  RealtimeSource(const RealtimeSource&) = delete;
  RealtimeSource& operator=(const RealtimeSource&) = delete;

  const StereoRig& rig() const override { return source_.rig(); }
  int num_frames() const override { return source_.num_frames(); }
  bool Next(Dataset::Frame& frame) override;
  // Frames dropped so far.
  int dropped() const;

 private:
  void Read();

  FrameSource& source_;
  double play_fps_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::optional<Dataset::Frame> newest_;
  std::exception_ptr error_;  // the source's exception, after newest_
  bool ended_ = false;
  bool stopping_ = false;
  int dropped_ = 0;
  std::thread reader_;  // last: started once the members it uses exist
};

}  // namespace drogue
