// Trajectory files: TUM (byte 0 even) and KITTI poses (odd).
#include "fuzz_input.h"
#include "pgff/common/trajectory_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const auto path = pgff::fuzz::WriteInput({data + 1, size - 1}, "poses.txt");
  pgff::fuzz::ExpectOnlyInputErrors([&] {
    pgff::ReadReport report;
    if (data[0] % 2 == 0) {
      pgff::ReadTum(path, &report);
    } else {
      pgff::ReadKitti(path, &report);
    }
  });
  return 0;
}
