// Pose topics of a log -> Trajectory (log_trajectory.h).
#include "pgff/loaders/log_trajectory.h"

#include <fmt/format.h>

#include "bag/log_reader.h"
#include "msgs/decode.h"
#include "pgff/common/error.h"

namespace pgff::loaders {

namespace {

struct PoseTopic {
  std::string name;           ///< the topic
  std::string parent, child;  ///< TFMessage only: the frames of the transform wanted
};

PoseTopic ParsePoseTopic(const std::string& text) {
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos) return {text, "", ""};
  const std::string frames = text.substr(colon + 1);
  const std::size_t dot = frames.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == frames.size()) {
    throw InputError(fmt::format("topic '{}': expected TOPIC or /tf:PARENT.CHILD", text));
  }
  return {text.substr(0, colon), frames.substr(0, dot), frames.substr(dot + 1)};
}

}  // namespace

std::vector<std::string> LogPoseTopics(const std::filesystem::path& log) {
  std::vector<std::string> names;
  const std::unique_ptr<LogReader> reader = OpenLogReader(log);  // alive for the loop (not a temporary)
  for (const LogTopic& topic : reader->Topics()) {
    if (msgs::IsPoseKind(msgs::KindOfType(topic.type)))
      names.push_back(fmt::format("{} ({})", topic.name, topic.type));
  }
  return names;
}

Trajectory ReadLogTrajectory(const std::filesystem::path& log, const std::string& topic_text) {
  const PoseTopic wanted = ParsePoseTopic(topic_text);
  std::unique_ptr<LogReader> reader = OpenLogReader(log);
  const std::vector<LogTopic>& topics = reader->Topics();
  std::size_t index = topics.size();
  for (std::size_t i = 0; i < topics.size(); ++i) {
    if (topics[i].name == wanted.name) index = i;
  }
  const std::string available = fmt::format("{}", fmt::join(LogPoseTopics(log), ", "));
  if (index == topics.size()) {
    throw InputError(fmt::format("{}: no topic {}; pose topics: {}", log.string(), wanted.name,
                                 available.empty() ? "none" : available));
  }
  const LogTopic& topic = topics[index];
  const msgs::MessageKind kind = msgs::KindOfType(topic.type);
  if (!msgs::IsPoseKind(kind)) {
    throw InputError(fmt::format("{}: topic {} has type {}, not a pose type; pose topics: {}", log.string(),
                                 topic.name, topic.type, available.empty() ? "none" : available));
  }
  if (kind == msgs::MessageKind::kTfMessage && wanted.child.empty()) {
    throw InputError(fmt::format("{}: topic {} is a TFMessage: name the transform as {}:PARENT.CHILD",
                                 log.string(), topic.name, topic.name));
  }
  reader->SelectTopics({index});
  Trajectory trajectory;
  while (std::optional<LogMessage> message = reader->Next()) {
    const std::string what = fmt::format("{}: message {} on {}", log.string(), message->index, topic.name);
    for (const msgs::StampedPose& pose : msgs::DecodePoses(topic, message->data, what)) {
      if (!wanted.child.empty() &&
          (msgs::TfFrameName(pose.header.frame_id) != msgs::TfFrameName(wanted.parent) ||
           msgs::TfFrameName(pose.child_frame_id) != msgs::TfFrameName(wanted.child))) {
        continue;
      }
      trajectory.Add(pose.header.stamp_ns, pose.pose);
    }
  }
  if (trajectory.Empty()) {
    throw InputError(fmt::format("{}: topic {} holds no {}", log.string(), topic_text,
                                 wanted.child.empty()
                                     ? std::string("poses")
                                     : fmt::format("transform {} -> {}", wanted.parent, wanted.child)));
  }
  return trajectory;
}

}  // namespace pgff::loaders
