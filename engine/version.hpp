#pragma once

#include <string>

namespace cohesim {
inline constexpr const char* kCohesimVersion = COHESIM_VERSION;
// The build type and -march this binary was made for (CMakeLists.txt): the DEM is chaotic, so another build
// makes other packings and runs of the same case.
inline constexpr const char* kBuildTarget = COHESIM_BUILD_TARGET;

// What a cache key adds for this build: nothing for the reference build (Release, x86-64-v3), whose keys stay
// as they were; " build=<target>" for any other, so that its packings and runs never pass for the reference's.
inline std::string build_key_suffix() {
  const std::string target = kBuildTarget;
  return target == "Release/x86-64-v3" ? std::string() : " build=" + target;
}
}  // namespace cohesim
