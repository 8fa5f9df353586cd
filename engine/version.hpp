#pragma once

#include <string>

namespace cohesim {
inline constexpr const char* kCohesimVersion = COHESIM_VERSION;
// The build type and -march this binary was made for (CMakeLists.txt): the DEM is chaotic, so another build
// makes other packings and runs of the same case.
inline constexpr const char* kBuildTarget = COHESIM_BUILD_TARGET;

// The revision of the engine's arithmetic, raised whenever a change makes a case compute other bits on the same
// build target, so that no cache passes an older binary's packings and runs for this one's. 2: the contact
// loop vectorised. 3: the liquid's kernels vectorised and reordered, three smoothing sweeps a side in the
// pressure's V-cycle, the interpolation to the particles summed axis by axis (coupled runs end in other
// last bits; DEM-only runs, packings included, compute the same bits as under 2).
inline constexpr int kArithmeticRevision = 3;

// The revision of the neighbour list's rule where near-pair forces act (lubrication, the cohesion range), in the
// cache key of those cases alone: the others compute the same bits under it. 2: the list rebuilt once a
// particle moved (skin − reach)/2, not skin/2, so that no pair within reach goes unlisted.
inline constexpr int kNearPairRevision = 2;

// What a cache key adds for this build: the arithmetic's revision, and " build=<target>" for any build but the
// reference (Release, x86-64-v3), so that its packings and runs never pass for the reference's.
inline std::string build_key_suffix() {
  const std::string target = kBuildTarget;
  std::string suffix = " arithmetic=" + std::to_string(kArithmeticRevision);
  if (target != "Release/x86-64-v3") suffix += " build=" + target;
  return suffix;
}
}  // namespace cohesim
