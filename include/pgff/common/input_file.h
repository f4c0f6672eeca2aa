// Checks made before an input file is opened (issue 25): a FIFO blocks an ifstream's open forever and a
// device (/dev/zero) reads without end, so only regular files are read; and a file's size bounds every
// count read from its header before anything is allocated from it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string_view>

namespace pgff {

/// Throws InputError "<path>: expected a regular file, found a FIFO|device|socket|folder (refused: ...)"
/// when path (symlinks followed) exists and is not a regular file. A missing path is left to the caller's
/// open, which names what the file should hold.
void RequireRegularFile(const std::filesystem::path& path);

/// RequireRegularFile, then the file's size in bytes.
std::uintmax_t RegularFileSize(const std::filesystem::path& path);

/// RegularFileSize, throwing InputError naming `what` when the file is larger than max_bytes (a size
/// ceiling before a parser that holds the whole text, e.g. YAML, is let loose on it).
std::uintmax_t RequireFileAtMost(const std::filesystem::path& path, std::uintmax_t max_bytes,
                                 std::string_view what);

}  // namespace pgff
