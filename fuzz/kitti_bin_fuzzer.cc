// KITTI velodyne .bin scans (float32 x y z reflectance records).
#include "fuzz_input.h"
#include "pgff/loaders/kitti.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = pgff::fuzz::WriteInput({data, size}, "000000.bin");
  pgff::fuzz::ExpectOnlyInputErrors([&] { pgff::loaders::ReadKittiBin(path); });
  return 0;
}
