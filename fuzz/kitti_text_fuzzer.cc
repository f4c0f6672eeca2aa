// KITTI text files: byte 0 picks times.txt (ReadTimes), calib.txt (Tr, ReadKittiCalibTr) or a 4x4 /
// 3x4 matrix file (ReadMatrix4); the rest is the file.
#include "fuzz_input.h"
#include "pgff/common/trajectory_io.h"
#include "pgff/loaders/kitti.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const auto path = pgff::fuzz::WriteInput({data + 1, size - 1}, "input.txt");
  pgff::fuzz::ExpectOnlyInputErrors([&] {
    switch (data[0] % 3) {
      case 0: pgff::ReadTimes(path); break;
      case 1: pgff::loaders::ReadKittiCalibTr(path); break;
      default: pgff::loaders::ReadMatrix4(path); break;
    }
  });
  return 0;
}
