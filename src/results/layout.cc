#include "pgff/results/layout.h"

#include <fmt/format.h>

namespace pgff::results {

std::string SnapshotFileName(std::size_t index) {
  return fmt::format("frame_{:06d}.ply", index);
}

}  // namespace pgff::results
