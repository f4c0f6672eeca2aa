#include "pgff/common/trajectory.h"

namespace pgff {

double Trajectory::PathLengthM() const {
  double length = 0.0;
  for (std::size_t i = 1; i < poses.size(); ++i) length += (Position(i) - Position(i - 1)).norm();
  return length;
}

}  // namespace pgff
