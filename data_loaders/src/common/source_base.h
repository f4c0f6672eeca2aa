// Internal base of the loaders that can pass over frames without decoding them, so that --frames A:B
// does not read the points of the frames before A.
#pragma once

#include <cstddef>

#include "pgff/pipeline/sequence_source.h"

namespace pgff::loaders {

class SkippableSource : public SequenceSource {
 public:
  /// Moves past up to `count` frames without reading their points (IMU and ground-truth streams advance
  /// with them); returns how many were passed (fewer when the source ended).
  virtual std::size_t Skip(std::size_t count) = 0;
};

}  // namespace pgff::loaders
