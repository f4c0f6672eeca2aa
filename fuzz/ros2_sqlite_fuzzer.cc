// ROS 2 bag, sqlite3 storage: a bare .db3 made of the input's bytes (sqlite's own parser, then the topics
// and messages tables as the reader queries them), every message decoded by its type.
#include "bag/ros2_sqlite_reader.h"
#include "decode_message.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = pgff::fuzz::WriteInput({data, size}, "input.db3");
  pgff::fuzz::ExpectOnlyInputErrors([&] {
    const auto reader = pgff::loaders::OpenRos2Sqlite(path);
    pgff::fuzz::ReadAllMessages(*reader, 100000);
  });
  return 0;
}
