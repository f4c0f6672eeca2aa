// NCLT velodyne_sync/<utime>.bin scans (byte 0 even) and the velodyne_hits.bin packet stream (odd).
#include "fuzz_input.h"
#include "pgff/loaders/nclt.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const auto path = pgff::fuzz::WriteInput({data + 1, size - 1}, "1326652795280148.bin");
  pgff::fuzz::ExpectOnlyInputErrors([&] {
    if (data[0] % 2 == 0) {
      pgff::loaders::ReadNcltSyncScan(path);
      return;
    }
    pgff::loaders::NcltHitsReader reader(path);
    pgff::loaders::NcltHitsPacket packet;
    while (reader.Next(packet)) {
    }
  });
  return 0;
}
