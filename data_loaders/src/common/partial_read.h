// Whole-file tables read up front (KITTI times.txt and poses) with the eval readers, but without losing the
// frames before a bad line (DESIGN.md 1.6): when the reader fails at line N, the lines before N are read
// again on their own and the error is kept, to be raised by the first frame that needs line N or later.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "pgff/common/error.h"

namespace pgff::loaders {

template <typename T>
struct PartialRead {
  T value;            ///< everything before the bad line (all of it when error is empty)
  std::string error;  ///< the reader's message for the bad line, empty when the file is good
};

namespace detail {
/// The 1-based line that an eval reader's message "<path>:<line>: ..." names, or nullopt.
std::optional<std::size_t> ErrorLine(const std::filesystem::path& path, const std::string& message);
/// A temporary copy of the first `lines` lines of `path`; removed by the caller.
std::filesystem::path CopyFirstLines(const std::filesystem::path& path, std::size_t lines);
}  // namespace detail

/// `read(path)` (e.g. pgff::ReadTimes); on an InputError that names a line, the prefix before that line.
template <typename Reader>
auto ReadPartially(const std::filesystem::path& path, Reader read) -> PartialRead<decltype(read(path))> {
  try {
    return {read(path), ""};
  } catch (const InputError& e) {
    const std::optional<std::size_t> line = detail::ErrorLine(path, e.what());
    if (!line) throw;
    const std::filesystem::path prefix = detail::CopyFirstLines(path, *line - 1);
    try {
      auto value = read(prefix);
      std::filesystem::remove(prefix);
      return {std::move(value), e.what()};
    } catch (const InputError&) {
      std::filesystem::remove(prefix);
      throw e;  // the prefix is not readable on its own (e.g. empty): report the original problem
    }
  }
}

}  // namespace pgff::loaders
