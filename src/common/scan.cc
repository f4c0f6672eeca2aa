#include "pgff/common/scan.h"

#include <fmt/format.h>

#include "pgff/common/error.h"

namespace pgff {

namespace {

template <typename T>
void FilterVector(std::vector<T>& values, const std::vector<bool>& keep) {
  if (values.empty()) return;
  std::size_t out = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (keep[i]) values[out++] = values[i];
  }
  values.resize(out);
}

}  // namespace

void Scan::Reserve(std::size_t n) {
  points_lidar.reserve(n);
  time_offset_s.reserve(n);
  intensity.reserve(n);
  ring.reserve(n);
}

void Scan::Filter(const std::vector<bool>& keep) {
  PGFF_CHECK(keep.size() == Size(), "keep mask has {} entries for {} points", keep.size(), Size());
  FilterVector(points_lidar, keep);
  FilterVector(time_offset_s, keep);
  FilterVector(intensity, keep);
  FilterVector(ring, keep);
}

std::string Scan::CheckConsistent() const {
  const std::size_t n = Size();
  auto check = [n](const char* name, std::size_t size) -> std::string {
    if (size == 0 || size == n) return {};
    return fmt::format("{} has {} entries for {} points", name, size, n);
  };
  for (const std::string& msg : {check("time_offset_s", time_offset_s.size()),
                                 check("intensity", intensity.size()), check("ring", ring.size())}) {
    if (!msg.empty()) return msg;
  }
  if (duration_s < 0.0) return fmt::format("negative sweep duration {} s", duration_s);
  return {};
}

}  // namespace pgff
