// ROS 1 bag v2.0: bag header, index (connections, chunk infos), chunks (none / bz2 / lz4), and every
// message decoded by its type.
#include "bag/rosbag1_reader.h"
#include "decode_message.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = pgff::fuzz::WriteInput({data, size}, "input.bag");
  pgff::fuzz::ExpectOnlyInputErrors([&] {
    pgff::loaders::Rosbag1Reader reader(path);
    pgff::fuzz::ReadAllMessages(reader, 100000);
  });
  return 0;
}
