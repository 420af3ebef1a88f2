#pragma once
// sbfdem version; kept in step with project(VERSION) in the top-level CMakeLists.txt.
#define SBFDEM_VERSION_MAJOR 0
#define SBFDEM_VERSION_MINOR 1
#define SBFDEM_VERSION_PATCH 0

namespace sbfdem {
inline constexpr int version_major = SBFDEM_VERSION_MAJOR;
inline constexpr int version_minor = SBFDEM_VERSION_MINOR;
inline constexpr int version_patch = SBFDEM_VERSION_PATCH;
inline constexpr const char* version_string = "0.1.0";
}  // namespace sbfdem
