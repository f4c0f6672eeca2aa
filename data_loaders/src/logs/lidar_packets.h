// LiDAR packet topics of a log through the pcap decoders: velodyne_msgs/VelodyneScan and
// ouster_ros/PacketMsg.
#pragma once

#include <memory>
#include <string>

#include "logs/lidar_messages.h"

namespace pgff::loaders {

std::unique_ptr<LidarMessages> MakeVelodyneScanMessages(const LoaderOptions& options,
                                                        const std::string& log_name);
std::unique_ptr<LidarMessages> MakeOusterPacketMessages(const std::string& metadata_json,
                                                        const LoaderOptions& options,
                                                        const std::string& log_name);

}  // namespace pgff::loaders
