// MCAP: header, summary (schemas, channels, statistics, chunk indexes), footer, chunks (none / lz4 /
// zstd), the scan of a file without summary, and every message decoded by its channel's schema.
#include "bag/mcap_reader.h"
#include "decode_message.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = pgff::fuzz::WriteInput({data, size}, "input.mcap");
  pgff::fuzz::ExpectOnlyInputErrors([&] {
    // A small chunk ceiling, so that the check before allocating is reached by small inputs.
    const auto reader = pgff::loaders::OpenMcap(path, {.max_chunk_bytes = 1 << 20});
    pgff::fuzz::ReadAllMessages(*reader, 100000);
  });
  return 0;
}
