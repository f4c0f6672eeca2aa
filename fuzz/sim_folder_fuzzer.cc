// The simulator's folder: manifest.json from the input (two-byte length prefix), then frames.csv, the
// first scan file and imu.csv from the following prefixed parts; every frame read.
#include "fuzz_input.h"
#include "pgff/loaders/sim_format.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using pgff::fuzz::TakePrefixed;
  using pgff::fuzz::WriteInput;
  pgff::fuzz::Bytes rest(data, size);
  const auto dir = pgff::fuzz::ScratchDir() / "sim";
  WriteInput(TakePrefixed(rest), "sim/manifest.json");
  WriteInput(TakePrefixed(rest), "sim/frames.csv");
  WriteInput(TakePrefixed(rest), "sim/scans/000000.bin");
  WriteInput(rest, "sim/imu.csv");
  pgff::fuzz::ExpectOnlyInputErrors([&] {
    const auto source = pgff::loaders::OpenSimSequence(dir);
    source->Info();
    for (int frame = 0; frame < 1000 && source->Next(); ++frame) {
    }
  });
  return 0;
}
