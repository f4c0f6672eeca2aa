#include "pgff/mapping/attributed_cloud.h"

#include <fmt/format.h>

namespace pgff {

const std::vector<float>* AttributedCloud::Find(std::string_view name) const {
  for (const PointAttribute& a : attributes) {
    if (a.name == name) return &a.values;
  }
  return nullptr;
}

std::string AttributedCloud::CheckConsistent() const {
  for (std::size_t k = 0; k < attributes.size(); ++k) {
    const PointAttribute& a = attributes[k];
    if (a.values.size() != points.size()) {
      return fmt::format("attribute '{}' has {} values for {} points", a.name, a.values.size(),
                         points.size());
    }
    for (std::size_t m = 0; m < k; ++m) {
      if (attributes[m].name == a.name) return fmt::format("attribute '{}' appears twice", a.name);
    }
  }
  return {};
}

}  // namespace pgff
