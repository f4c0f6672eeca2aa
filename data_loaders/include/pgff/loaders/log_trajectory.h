// Trajectories recorded in logs, as evo's bag mode reads them: `pgff eval ate|rpe --bag LOG --ref TOPIC
// --est TOPIC` and `pgff run --gt-topic`. ROS 1 bags, ROS 2 bags and MCAP files.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "pgff/common/trajectory.h"

namespace pgff::loaders {

/// The poses on `topic`, stamped with their header stamps: geometry_msgs/PoseStamped, nav_msgs/Odometry
/// (pose.pose), geometry_msgs/TransformStamped, or tf2_msgs/TFMessage as "/tf:PARENT.CHILD" (evo's
/// spelling: the transforms from PARENT to CHILD on /tf). Poses are T_frame_child as the message states.
/// Throws InputError naming the log and topic when the topic is absent, not a pose type (listing the pose
/// topics there are), or holds no pose; a bad message names its index.
Trajectory ReadLogTrajectory(const std::filesystem::path& log, const std::string& topic);

/// The topics of `log` a trajectory can be read from ("name (type)").
std::vector<std::string> LogPoseTopics(const std::filesystem::path& log);

}  // namespace pgff::loaders
