// Classic pcap: global header (either byte order, us / ns), records, Ethernet / VLAN / SLL / raw IPv4,
// IPv4 fragment reassembly, UDP.
#include "fuzz_input.h"
#include "packets/pcap_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = pgff::fuzz::WriteInput({data, size}, "input.pcap");
  pgff::fuzz::ExpectOnlyInputErrors([&] {
    pgff::loaders::PcapReader reader(path);
    while (reader.Next()) {
    }
    reader.Warnings();
  });
  return 0;
}
