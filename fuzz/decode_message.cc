#include "decode_message.h"

#include "fuzz_input.h"
#include "logs/pointcloud2_scan.h"
#include "msgs/decode.h"
#include "packets/velodyne_decoder.h"

namespace pgff::fuzz {

using namespace pgff::loaders;

void DecodeMessage(const LogTopic& topic, ByteSpan bytes, const std::string& what) {
  switch (msgs::KindOfType(topic.type)) {
    case msgs::MessageKind::kPointCloud2:
      ToScan(msgs::DecodePointCloud2(topic, bytes, what), PointCloud2Options{}, what);
      break;
    case msgs::MessageKind::kImu: msgs::DecodeImu(topic, bytes, what); break;
    case msgs::MessageKind::kOusterPacket: msgs::DecodePacket(topic, bytes, what); break;
    case msgs::MessageKind::kString: msgs::DecodeString(topic, bytes, what); break;
    case msgs::MessageKind::kVelodyneScan: {
      const msgs::VelodyneScan scan = msgs::DecodeVelodyneScan(topic, bytes, what);
      VelodyneDecoder decoder(std::nullopt, VelodyneDecoderOptions{});
      std::vector<Scan> sweeps;
      ImuSamples imu;
      DecodeVelodyneScan(scan, decoder, what, sweeps, imu);
      decoder.Finish();
      break;
    }
    case msgs::MessageKind::kPoseStamped:
    case msgs::MessageKind::kOdometry:
    case msgs::MessageKind::kTransformStamped:
    case msgs::MessageKind::kTfMessage: msgs::DecodePoses(topic, bytes, what); break;
    case msgs::MessageKind::kUnknown: break;
  }
}

void ReadAllMessages(LogReader& reader, std::size_t max_messages) {
  reader.Warnings();
  for (std::size_t i = 0; i < max_messages; ++i) {
    const std::optional<LogMessage> message = reader.Next();
    if (!message) return;
    if (message->topic >= reader.Topics().size()) {
      PGFF_CHECK(false, "message {} names topic {} of {}", i, message->topic, reader.Topics().size());
    }
    ExpectOnlyInputErrors([&] { DecodeMessage(reader.Topics()[message->topic], message->data, "message"); });
  }
}

}  // namespace pgff::fuzz
