#pragma once

namespace pgff {

/// The project version (from CMake's project()).
const char* VersionString();

}  // namespace pgff
