// Folders of one-file-per-scan data: sorted listings, numeric file names, stamps from names, and the
// nominal scan period of a stamp list.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "pgff/common/time.h"

namespace pgff::loaders {

/// The regular files in `dir` whose extension is `extension` (".bin", lower case compared), sorted by
/// name. Throws InputError naming the folder when it cannot be listed.
std::vector<std::filesystem::path> ListFiles(const std::filesystem::path& dir, const std::string& extension);

/// The file name without extension as a non-negative integer (digits only), or nullopt.
std::optional<std::int64_t> NumericStem(const std::filesystem::path& path);

/// A stamp read from a file name: an integer of 10 digits (s), 13 (ms), 16 (us) or 19 (ns) since the UNIX
/// epoch, or a decimal number of seconds with a '.' ("1305031102.175304"). Short integers such as
/// "000042" are frame numbers, not stamps: nullopt.
std::optional<TimeNs> StampFromFileName(const std::filesystem::path& path);

/// The median of the positive differences of consecutive stamps (the nominal scan period); nullopt when
/// there are fewer than two stamps.
std::optional<TimeNs> MedianPeriod(const std::vector<TimeNs>& stamps_ns);

/// The first existing path of `candidates`, or nullopt.
std::optional<std::filesystem::path> FirstExisting(const std::vector<std::filesystem::path>& candidates);

}  // namespace pgff::loaders
