#pragma once

namespace cohesim {
inline constexpr const char* kCohesimVersion = COHESIM_VERSION;
}
