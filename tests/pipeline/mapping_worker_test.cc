// MappingWorker (src/pipeline/mapping_worker.h): the back end's thread must consume every frame once, in
// order, hand the loops back in commit order, and turn a failure into one rethrow with nothing after it.
#include "mapping_worker.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <thread>

namespace pgff::pipeline {
namespace {

LioFrameOutput FrameWithIndex(std::size_t index) {
  LioFrameOutput out;
  out.has_pose = true;
  out.diagnostics.index = index;
  return out;
}

// Records the frames it sees; every third frame "commits" a loop named by the frame; throws at fail_at.
struct RecordingConsumer {
  std::vector<std::size_t> seen;
  std::size_t fail_at = static_cast<std::size_t>(-1);
  std::vector<LoopEvent> operator()(const LioFrameOutput& out) {
    const std::size_t index = out.diagnostics.index;
    if (index == fail_at) throw std::runtime_error("back end failed at frame " + std::to_string(index));
    seen.push_back(index);
    // Slow now and then, so that the queue fills and Push has to wait.
    if (index % 7 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    if (index % 3 != 0) return {};
    LoopEvent e;
    e.hypothesis_id = static_cast<int>(index);
    return {e};
  }
};

std::vector<int> Ids(const std::vector<LoopEvent>& events) {
  std::vector<int> ids;
  for (const LoopEvent& e : events) ids.push_back(e.hypothesis_id);
  return ids;
}

TEST(MappingWorkerTest, ThreadedConsumesEveryFrameInOrderLikeTheCallingThread) {
  constexpr std::size_t kFrames = 60;
  for (const bool threaded : {false, true}) {
    RecordingConsumer consumer;
    std::vector<int> committed;
    {
      MappingWorker worker([&](const LioFrameOutput& out) { return consumer(out); }, threaded, 3);
      for (std::size_t i = 0; i < kFrames; ++i) {
        worker.Push(FrameWithIndex(i));
        for (int id : Ids(worker.TakeCommitted())) committed.push_back(id);
      }
      worker.Drain();
      for (int id : Ids(worker.TakeCommitted())) committed.push_back(id);
      EXPECT_TRUE(worker.TakeCommitted().empty());
    }
    ASSERT_EQ(consumer.seen.size(), kFrames) << "threaded " << threaded;
    for (std::size_t i = 0; i < kFrames; ++i) EXPECT_EQ(consumer.seen[i], i);
    ASSERT_EQ(committed.size(), kFrames / 3);
    for (std::size_t k = 0; k < committed.size(); ++k) EXPECT_EQ(committed[k], static_cast<int>(3 * k));
  }
}

TEST(MappingWorkerTest, AFailureIsRethrownOnceAndNothingAfterItIsConsumed) {
  for (const bool threaded : {false, true}) {
    RecordingConsumer consumer;
    consumer.fail_at = 10;
    MappingWorker worker([&](const LioFrameOutput& out) { return consumer(out); }, threaded, 2);
    int rethrown = 0;
    std::string message;
    for (std::size_t i = 0; i < 30; ++i) {
      try {
        worker.Push(FrameWithIndex(i));
      } catch (const std::runtime_error& e) {
        ++rethrown;
        message = e.what();
      }
    }
    try {
      worker.Drain();
    } catch (const std::runtime_error& e) {
      ++rethrown;
      message = e.what();
    }
    EXPECT_EQ(rethrown, 1) << "threaded " << threaded;
    EXPECT_EQ(message, "back end failed at frame 10");
    ASSERT_EQ(consumer.seen.size(), 10u) << "threaded " << threaded;  // frames 0-9, none after the failure
    EXPECT_EQ(consumer.seen.back(), 9u);
    EXPECT_EQ(Ids(worker.TakeCommitted()), (std::vector<int>{0, 3, 6, 9}));
  }
}

}  // namespace
}  // namespace pgff::pipeline
