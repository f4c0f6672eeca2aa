// The back end of a run (MappingSession: keyframes, loop closure, pose graph) on its own thread beside
// the odometry (private to the pipeline module). The paper runs loop closure on a thread of its own
// (section 3.6.1); offline, this overlaps the keyframes' place recognition and GICP verification with the
// next frames' odometry instead of adding their time to it (issue 21's throughput).
//
// Determinism: the session depends only on the frames it is given, in order, and the odometry never reads
// the session (MappingSession works on odometry poses), so the thread changes when the work is done, not
// its result. Loop events are handed back in commit order by TakeCommitted, on the caller's thread.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "pgff/odometry/lio.h"
#include "pgff/pipeline/mapping_session.h"

namespace pgff::pipeline {

class MappingWorker {
 public:
  /// consume: what is done with each frame (on the worker's thread when threaded, in Push otherwise); it
  /// returns the loops it committed. queue_frames bounds the frames waiting (memory: a frame holds its
  /// deskewed scan, about 1-3 MB).
  using Consumer = std::function<std::vector<LoopEvent>(const LioFrameOutput&)>;
  MappingWorker(Consumer consume, bool threaded, std::size_t queue_frames = 4);
  /// Joins the thread; frames still queued are dropped (Drain first to keep them).
  ~MappingWorker();
  MappingWorker(const MappingWorker&) = delete;
  MappingWorker& operator=(const MappingWorker&) = delete;

  /// Hands a frame over (blocks while queue_frames wait). Rethrows, once, what the consumer threw on an
  /// earlier frame; the frames after that one are not consumed.
  void Push(LioFrameOutput out);
  /// Waits until every frame pushed is consumed; rethrows the consumer's exception as Push does.
  void Drain();
  /// The loops committed since the last call, in commit order.
  std::vector<LoopEvent> TakeCommitted();

 private:
  void Run();
  void RethrowOnce(std::unique_lock<std::mutex>& lock);

  Consumer consume_;
  std::size_t queue_frames_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<LioFrameOutput> queue_;
  std::vector<LoopEvent> committed_;
  std::exception_ptr error_;
  bool error_reported_ = false;
  bool busy_ = false, stop_ = false;
  std::thread thread_;  // last: started once the members above exist
};

}  // namespace pgff::pipeline
