// The results module's PLY codec (map.ply): header, ascii and binary_little_endian bodies.
#include "fuzz_input.h"
#include "pgff/results/ply.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = pgff::fuzz::WriteInput({data, size}, "map.ply");
  pgff::fuzz::ExpectOnlyInputErrors([&] { pgff::results::ReadPly(path); });
  return 0;
}
