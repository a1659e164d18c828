#pragma once
// What every harness holds its target to (docs/reliability.md, "Fuzzing"): a refusal is one line that names
// the input's origin; an accepted input gives finite numbers. A violation aborts with what was found, so that
// libFuzzer keeps the input as a finding just as it does a crash or a sanitizer report.
#include <Eigen/Core>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include <cmath>

#include "sim/core/types.hpp"

namespace rds::fuzz {

[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "rds fuzz finding: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

inline std::string_view text_of(const uint8_t* data, size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// With RDS_FUZZ_VERBOSE set: what became of an input (replaying a corpus by hand shows what it reaches).
inline void note(const std::string& what) {
  static const bool verbose = std::getenv("RDS_FUZZ_VERBOSE") != nullptr;
  if (verbose) std::fprintf(stderr, "  %s\n", what.substr(0, 300).c_str());
}

// A refusal's text: "<origin>: ...", one line, not empty after the origin.
inline void check_refusal(const std::string& error, const std::string& origin) {
  note("refused: " + error);
  if (error.rfind(origin + ": ", 0) != 0 || error.size() <= origin.size() + 2)
    finding("the message does not start with \"" + origin + ": \": " + error.substr(0, 300));
  if (error.find('\n') != std::string::npos) finding("the message has a line break: " + error.substr(0, 300));
}

template <class Derived>
void check_finite(const Eigen::DenseBase<Derived>& v, const char* what) {
  if (!v.allFinite()) finding(std::string(what) + " is not finite");
}
inline void check_finite(const Iso3& X, const char* what) {
  check_finite(X.matrix(), what);
}
inline void check_finite(double x, const char* what) {
  if (!std::isfinite(x)) finding(std::string(what) + " is not finite");
}

}  // namespace rds::fuzz
