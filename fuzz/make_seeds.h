// The seed generator's main (make_seeds.cc), callable from fuzz_all as well as from fuzz_make_seeds.
#pragma once

namespace pgff::fuzz {

/// argv: SHARED_DATA CORPUS. Writes CORPUS/<harness>/ seeds; returns 2 (usage on stderr) on wrong arguments.
int MakeSeedsMain(int argc, char** argv);

}  // namespace pgff::fuzz
