// A log as a SequenceSource (log_source.h): topic choice, a read up to the first sweep for the SequenceInfo,
// then messages -> sweeps + IMU -> frames.
#include "logs/log_source.h"

#include <fmt/format.h>

#include <exception>
#include <fstream>
#include <iterator>
#include <utility>

#include "bag/log_reader.h"
#include "common/streams.h"
#include "frames/frame_assembler.h"
#include "logs/lidar_messages.h"
#include "logs/log_streams.h"
#include "msgs/decode.h"
#include "pgff/common/error.h"
#include "pgff/loaders/log_trajectory.h"

namespace pgff::loaders {

namespace fs = std::filesystem;

namespace {

ImuSample ToImuSample(const msgs::Imu& imu) {
  ImuSample sample;
  sample.stamp_ns = imu.header.stamp_ns;
  sample.gyro_rad_s = imu.angular_velocity;
  sample.accel_mps2 = imu.linear_acceleration;
  return sample;
}

// The first message of `topic`, read with a second reader so that the main stream does not have to reach
// it first (the Ouster metadata string, the IMU's frame id).
template <typename Decode>
auto ReadFirst(const fs::path& path, std::size_t topic, Decode decode)
    -> std::optional<decltype(decode(std::declval<const LogTopic&>(), ByteSpan{}, std::string{}))> {
  std::unique_ptr<LogReader> reader = OpenLogReader(path);
  reader->SelectTopics({topic});
  const std::optional<LogMessage> message = reader->Next();
  if (!message) return std::nullopt;
  const LogTopic& t = reader->Topics()[topic];
  return decode(t, message->data, fmt::format("{}: message {} on {}", path.string(), message->index, t.name));
}

std::string ReadMetadataTopic(const fs::path& path, std::size_t topic) {
  const auto metadata = ReadFirst(path, topic, msgs::DecodeString);
  return metadata ? metadata->data : std::string();
}

std::optional<std::size_t> FindTopic(const std::vector<LogTopic>& topics,
                                     std::initializer_list<const char*> names,
                                     bool (*kind_ok)(msgs::MessageKind)) {
  for (std::size_t i = 0; i < topics.size(); ++i) {
    for (const char* name : names) {
      if (topics[i].name == name && kind_ok(msgs::KindOfType(topics[i].type))) return i;
    }
  }
  return std::nullopt;
}

bool IsTf(msgs::MessageKind kind) {
  return kind == msgs::MessageKind::kTfMessage;
}

// T_imu_lidar from the static transforms of the log: a transform between the two frames, either way round.
std::optional<Eigen::Isometry3d> StaticExtrinsic(const fs::path& path, std::size_t tf_topic,
                                                 const std::string& imu_frame,
                                                 const std::string& lidar_frame) {
  std::unique_ptr<LogReader> reader = OpenLogReader(path);
  reader->SelectTopics({tf_topic});
  const LogTopic& topic = reader->Topics()[tf_topic];
  while (std::optional<LogMessage> message = reader->Next()) {
    const std::string what = fmt::format("{}: message {} on {}", path.string(), message->index, topic.name);
    for (const msgs::StampedPose& t : msgs::DecodePoses(topic, message->data, what)) {
      const std::string parent = msgs::TfFrameName(t.header.frame_id),
                        child = msgs::TfFrameName(t.child_frame_id);
      if (parent == imu_frame && child == lidar_frame) return t.pose;
      if (parent == lidar_frame && child == imu_frame) return t.pose.inverse();
    }
  }
  return std::nullopt;
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot read the metadata file", path.string()));
  return std::string(std::istreambuf_iterator<char>(in), {});
}

class LogSequenceSource : public SequenceSource {
 public:
  LogSequenceSource(const fs::path& path, const std::string& format, const LoaderOptions& options)
      : path_(path),
        options_(options),
        reader_(OpenLogReader(path)),
        streams_(ChooseStreams(reader_->Topics(), options.lidar_topic, options.imu_topic, path.string())),
        frames_(streams_.imu_topic.has_value()) {
    std::string metadata;
    if (!options.metadata_file.empty()) {
      metadata = ReadFile(options.metadata_file);
    } else if (streams_.metadata_topic) {
      metadata = ReadMetadataTopic(path, *streams_.metadata_topic);
    }
    metadata_ = metadata;
    lidar_ = MakeLidarMessages(streams_, options, metadata_, path.string());
    std::vector<std::size_t> selected = {streams_.lidar_topic};
    if (streams_.imu_topic) selected.push_back(*streams_.imu_topic);
    reader_->SelectTopics(selected);
    info_.format = format;
    info_.path = path.string();
    info_.has_imu = streams_.imu_topic.has_value();
    info_.streams = streams_.notes;
    Probe();
    ReadExtrinsicFromTf();
    ReadGroundTruth();
  }

  const SequenceInfo& Info() const override {
    info_.warnings = warnings_;
    for (const std::string& w : reader_->Warnings()) info_.warnings.push_back(w);
    for (const std::string& w : lidar_->Warnings()) info_.warnings.push_back(w);
    for (std::string& w : frames_.Warnings()) info_.warnings.push_back(std::move(w));
    return info_;
  }

  std::optional<Frame> Next() override {
    while (true) {
      if (std::optional<Frame> frame = frames_.Pop()) {
        if (ground_truth_) frame->T_world_body_gt = ground_truth_->At(frame->scan.EndStampNs());
        return frame;
      }
      if (finished_) {
        if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
        return std::nullopt;
      }
      Step();
    }
  }

 private:
  // Reads one message; at the end (or at a bad record) flushes what was assembled so that the frames
  // before an error are still delivered, and the error comes after them.
  void Step() {
    try {
      std::optional<LogMessage> message = reader_->Next();
      if (message) return Dispatch(*message);
    } catch (const InputError&) {
      error_ = std::current_exception();
    }
    std::vector<Scan> sweeps;
    lidar_->Finish(sweeps);
    for (Scan& sweep : sweeps) frames_.AddSweep(std::move(sweep));
    frames_.Finish();
    finished_ = true;
  }

  void Dispatch(const LogMessage& message) {
    const LogTopic& topic = reader_->Topics()[message.topic];
    const std::string what = fmt::format("{}: message {} on {}", path_.string(), message.index, topic.name);
    std::vector<Scan> sweeps;
    ImuSamples imu;
    if (message.topic == streams_.lidar_topic) {
      lidar_->AddLidar(topic, message, what, sweeps, imu);
    } else if (streams_.imu == ImuStreamKind::kOusterPackets) {
      lidar_->AddImuPacket(topic, message, what, imu);
    } else {
      imu.push_back(ToImuSample(msgs::DecodeImu(topic, message.data, what)));
    }
    for (const ImuSample& sample : imu) {
      if (streams_.imu_topic) frames_.AddImu(sample);
    }
    for (Scan& sweep : sweeps) frames_.AddSweep(std::move(sweep));
  }

  // Reads up to the first complete sweep, which fills what Info() must say before Next() is called
  // (point time, model, extrinsic). What it read stays queued for Next().
  void Probe() {
    while (!frames_.FirstHeldSweep() && !finished_) Step();
    const Scan* first = frames_.FirstHeldSweep();
    if (!first) {
      if (error_) {
        try {
          std::rethrow_exception(std::exchange(error_, nullptr));
        } catch (const InputError& error) {
          throw InputError(fmt::format("{} (while reading the first sweep)", error.what()));
        }
      }
      throw InputError(fmt::format("{}: the LiDAR topic holds no sweep", path_.string()));
    }
    info_.has_point_time = first->HasTime();
    info_.point_time_note = lidar_->PointTimeNote();
    info_.lidar_model = lidar_->Model();
    lidar_frame_ = msgs::TfFrameName(lidar_->FrameId());
    if (const std::optional<Eigen::Isometry3d> T = lidar_->ExtrinsicImuLidar()) {
      info_.T_imu_lidar = *T;
      info_.extrinsic_known = true;
    }
  }

  // /tf_static (or /tf) holding the IMU -> LiDAR transform, as a robot's static transform publisher writes
  // it; the Ouster metadata, when there is one, says the same and comes first.
  void ReadExtrinsicFromTf() {
    if (info_.extrinsic_known || !streams_.imu_topic || streams_.imu != ImuStreamKind::kImu) return;
    const std::optional<std::size_t> tf = FindTopic(reader_->Topics(), {"/tf_static", "tf_static"}, IsTf);
    if (!tf || lidar_frame_.empty()) return;
    const auto imu = ReadFirst(path_, *streams_.imu_topic, msgs::DecodeImu);
    if (!imu || imu->header.frame_id.empty()) return;
    const std::string imu_frame = msgs::TfFrameName(imu->header.frame_id);
    if (const auto T = StaticExtrinsic(path_, *tf, imu_frame, lidar_frame_)) {
      info_.T_imu_lidar = *T;
      info_.extrinsic_known = true;
      info_.streams.push_back(
          fmt::format("extrinsic: {} -> {} from {}", imu_frame, lidar_frame_, reader_->Topics()[*tf].name));
    }
  }

  // --gt-topic, or a pose topic named /ground_truth or /groundtruth: T_world_body at each sweep end,
  // interpolated (the body is the frame the poses are of, the IMU when the log was exported by pgff).
  void ReadGroundTruth() {
    std::string topic = options_.gt_topic;
    const bool automatic = topic.empty();
    if (automatic) {
      const auto found = FindTopic(reader_->Topics(), {"/ground_truth", "/groundtruth"}, msgs::IsPoseKind);
      if (!found) return;
      topic = reader_->Topics()[*found].name;
    }
    std::shared_ptr<Trajectory> trajectory;
    try {
      trajectory = std::make_shared<Trajectory>(ReadLogTrajectory(path_, topic));
    } catch (const InputError& error) {
      if (!automatic) throw;  // asked for with --gt-topic: its failure is the run's
      warnings_.push_back(fmt::format("ground truth: topic {} not used: {}", topic, error.what()));
      return;
    }
    auto next = std::make_shared<std::size_t>(0);
    ground_truth_.emplace([trajectory, next]() -> std::optional<StampedPose> {
      if (*next >= trajectory->Size()) return std::nullopt;
      const std::size_t i = (*next)++;
      return StampedPose{trajectory->stamps_ns[i], trajectory->poses[i]};
    });
    info_.has_ground_truth = true;
    info_.ground_truth_note = fmt::format(
        "T_world_body from topic {} ({} poses), interpolated to the sweep ends", topic, trajectory->Size());
  }

  fs::path path_;
  LoaderOptions options_;
  std::unique_ptr<LogReader> reader_;
  LogStreams streams_;
  FrameAssembler frames_;
  std::unique_ptr<LidarMessages> lidar_;
  std::string metadata_;
  std::string lidar_frame_;
  std::optional<PoseTrack> ground_truth_;
  mutable SequenceInfo info_;
  std::vector<std::string> warnings_;
  std::exception_ptr error_;
  bool finished_ = false;
};

}  // namespace

std::unique_ptr<SequenceSource> OpenLogSequence(const fs::path& path, const std::string& format,
                                                const LoaderOptions& options) {
  return std::make_unique<LogSequenceSource>(path, format, options);
}

}  // namespace pgff::loaders
