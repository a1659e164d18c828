#pragma once
// Status of hot-path calls (no exceptions there). Zero and positive: normal outcomes; negative: errors, one
// band per layer. The int32_t base goes straight into an IDL long. Numbers are stable: never renumber, only
// add.
#include <array>
#include <cstdint>
#include <string_view>

#include "sim/core/enum_names.hpp"

namespace rds {

enum class Status : int32_t {
  Ok = 0,
  Finished = 1,
  InvalidInput = -100,  // wrong size, NaN/inf, out-of-range argument
  JointLimit = -200,    // a joint reached a hard stop
  NonFinite = -201,     // the state became NaN/inf
  Diverged = -202,      // the state left its physical range (e.g. joint speed ≫ limit)
  FollowingError =
      -203,             // a controlled axis left its following-error limit (unstable gains, overloaded drive)
  SolverFailed = -300,  // a numeric method did not converge
  QueueFull = -400,
};

inline constexpr std::array<EnumName<Status>, 9> kStatusNames = {{
    {Status::Ok, "ok"},
    {Status::Finished, "finished"},
    {Status::InvalidInput, "invalid input"},
    {Status::JointLimit, "joint limit"},
    {Status::NonFinite, "non-finite state"},
    {Status::Diverged, "diverged"},
    {Status::FollowingError, "following error"},
    {Status::SolverFailed, "solver failed"},
    {Status::QueueFull, "queue full"},
}};
inline std::string_view to_string(Status s) {
  return name_in(kStatusNames, s);
}
inline bool is_error(Status s) {
  return static_cast<int32_t>(s) < 0;
}

}  // namespace rds
