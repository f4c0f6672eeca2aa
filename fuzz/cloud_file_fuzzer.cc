// A point-cloud folder's files through pgff's PCD and PLY readers: PCD (byte 0 even) and PLY (odd).
#include "cloud_folder/cloud_file.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const auto path = pgff::fuzz::WriteInput({data + 1, size - 1}, data[0] % 2 == 0 ? "cloud.pcd" : "cloud.ply");
  pgff::fuzz::ExpectOnlyInputErrors([&] { pgff::loaders::ReadCloudFile(path); });
  return 0;
}
