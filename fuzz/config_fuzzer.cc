// The YAML config loader (strict keys, enums, presets) and the validation after it.
#include <string>

#include "fuzz_input.h"
#include "pgff/app/config_loader.h"
#include "pgff/pipeline/config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  pgff::fuzz::ExpectOnlyInputErrors([&] {
    pgff::PgffConfig config;
    pgff::ApplyConfigText(text, "config.yaml", config);
    pgff::ValidateOrThrow(config, "config.yaml");
  });
  return 0;
}
