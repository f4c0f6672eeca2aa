#include "pgff/common/error.h"

#include <cstdio>
#include <cstdlib>

namespace pgff {

void CheckFailed(const char* file, int line, const char* condition, const std::string& message) {
  std::fprintf(stderr, "pgff: internal error at %s:%d: check '%s' failed: %s\n", file, line, condition,
               message.c_str());
  std::abort();
}

}  // namespace pgff
