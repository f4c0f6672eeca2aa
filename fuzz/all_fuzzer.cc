// fuzz_all: every harness in one binary, for the CI smoke run (scripts/fuzz.sh --smoke), which then links
// once instead of once per harness. It runs the harness whose name it is called by (fuzz_all/fuzz_<name>,
// symlinks made by the build), so that the reproduce line libFuzzer prints for a finding names the right
// harness; called as fuzz_make_seeds it writes the generated seeds, as the standalone fuzz_make_seeds does.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "all_harnesses.h"
#include "make_seeds.h"

namespace {

int (*g_test_one_input)(const std::uint8_t*, std::size_t) = nullptr;

}  // namespace

// libFuzzer calls this before it parses its flags, so an unknown name fails before any input is run.
extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) {
  const std::string called_as = std::filesystem::path((*argv)[0]).filename().string();
  if (called_as == "fuzz_make_seeds") std::exit(pgff::fuzz::MakeSeedsMain(*argc, *argv));
  for (const pgff::fuzz::Harness& harness : pgff::fuzz::AllHarnesses()) {
    if (called_as == "fuzz_" + std::string(harness.name)) {
      g_test_one_input = harness.test_one_input;
      return 0;
    }
  }
  std::fprintf(stderr, "fuzz_all: called as '%s'; run it through a symlink fuzz_<harness> (one of:",
               called_as.c_str());
  for (const pgff::fuzz::Harness& harness : pgff::fuzz::AllHarnesses()) {
    std::fprintf(stderr, " %.*s", static_cast<int>(harness.name.size()), harness.name.data());
  }
  std::fprintf(stderr, ") or fuzz_make_seeds\n");
  std::exit(2);
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return g_test_one_input(data, size);
}
