// Helpers shared by the harnesses: the fuzzer's bytes as a file (for readers that take a path) and the one
// rule every harness checks, that bad input ends in pgff::InputError and in nothing else.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "pgff/common/error.h"

namespace pgff::fuzz {

using Bytes = std::span<const std::uint8_t>;

/// This process's scratch folder (removed at exit): $TMPDIR/pgff-fuzz-<pid>.
const std::filesystem::path& ScratchDir();

/// Writes `bytes` to ScratchDir()/relative_path (folders created), replacing what the last input left.
std::filesystem::path WriteInput(Bytes bytes, const std::filesystem::path& relative_path);

/// Splits off a little-endian length-prefixed part: the first two bytes give its size (clamped to what
/// is left); `rest` keeps the bytes after it.
Bytes TakePrefixed(Bytes& rest);

/// Runs `read` on one input. InputError is the expected answer to bad input; any other exception, crash,
/// sanitizer report, leak or hang is a finding (libFuzzer stops and keeps the input).
template <class Read>
void ExpectOnlyInputErrors(Read&& read) {
  try {
    read();
  } catch (const pgff::InputError&) {
  }
}

}  // namespace pgff::fuzz
