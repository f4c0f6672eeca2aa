// Velodyne calibration files: VeloView's XML (byte 0 even) and the ROS driver / nebula YAML (odd).
#include <string>

#include "fuzz_input.h"
#include "packets/velodyne_calibration.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  pgff::fuzz::ExpectOnlyInputErrors([&] {
    if (data[0] % 2 == 0) {
      pgff::loaders::ParseVelodyneXml(text, "calibration.xml");
    } else {
      pgff::loaders::ParseVelodyneYaml(text, "calibration.yaml");
    }
  });
  return 0;
}
