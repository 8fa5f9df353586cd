// A short stable name for a text (cache keys): FNV-1a, 64 bit, as 16 hex digits.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

namespace cohesim {

inline std::string text_hash(const std::string& text) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace cohesim
