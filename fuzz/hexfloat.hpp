// Hex-float text for doubles ("0x1.8p-1"): bit-exact, so a counterexample reproduces.
#pragma once

#include <cstdio>
#include <string>

namespace sightline {

inline std::string hexfloat(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", x);
  return buf;
}

}  // namespace sightline
