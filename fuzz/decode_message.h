// One log message through the decoder its topic's type calls for, as the log source would use it.
#pragma once

#include <string>

#include "bag/byte_span.h"
#include "bag/log_reader.h"

namespace pgff::fuzz {

/// Decodes `bytes` as `topic` says (msgs/decode.h); a PointCloud2 is also turned into a Scan and a
/// VelodyneScan's packets are run through the Velodyne decoder.
void DecodeMessage(const loaders::LogTopic& topic, loaders::ByteSpan bytes, const std::string& what);

/// Opens nothing: reads every message of an open log (at most `max_messages`) through DecodeMessage,
/// catching the InputError of each message so that later ones are still read.
void ReadAllMessages(loaders::LogReader& reader, std::size_t max_messages);

}  // namespace pgff::fuzz
