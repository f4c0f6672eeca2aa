// Errors (STYLE.md): invariants abort with a message (PGFF_CHECK); expected failures are return values;
// exceptions only at I/O and config boundaries, caught in main and printed as one line.
#pragma once

#include <fmt/format.h>

#include <stdexcept>
#include <string>

namespace pgff {

/// Bad input at an I/O or config boundary. The message names the file, the record and what was expected.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A runtime failure that is not the input's fault (exit code 1).
class RuntimeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

[[noreturn]] void CheckFailed(const char* file, int line, const char* condition, const std::string& message);

}  // namespace pgff

/// Invariant check that stays on in release builds: a failure is a bug, reported and aborted.
#define PGFF_CHECK(condition, ...)                                                        \
  do {                                                                                    \
    if (!(condition)) ::pgff::CheckFailed(__FILE__, __LINE__, #condition, fmt::format(__VA_ARGS__)); \
  } while (false)
