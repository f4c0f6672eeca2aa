// Whole-file writes of the results folder are atomic: the content goes to "<name>.tmp-<pid>" in the same
// folder and is renamed over <name> once it is complete, so that a reader (or a run killed mid-write)
// sees either the old file or the new one, never half of one. frames.csv is the documented exception: it
// is streamed per frame so that an interrupted run keeps it.
#pragma once

#include <filesystem>
#include <functional>
#include <string_view>

namespace pgff::results {

/// The temporary name used for `path`: same folder, "<name>.tmp-<pid>".
std::filesystem::path TemporaryPathFor(const std::filesystem::path& path);

/// Calls write(temporary path), then renames the temporary file to `path`. When write throws, the
/// temporary file is removed and the exception passes on; `path` is then untouched. Throws RuntimeError
/// naming `path` when the rename fails.
void CommitAtomically(const std::filesystem::path& path,
                      const std::function<void(const std::filesystem::path& temporary)>& write);

/// Writes `content` to `path` atomically (binary, exact bytes). Throws RuntimeError naming the path.
void WriteFileAtomic(const std::filesystem::path& path, std::string_view content);

}  // namespace pgff::results
