#pragma once
// What is wrong with one field of user input, for checks that run on structures built in code (a session's
// service arguments) as well as on files: the field as a file spells it (a JSON pointer, absolute or relative
// to the object checked) and what is wrong with it.
#include <optional>
#include <string>

namespace rds {

struct FieldProblem {
  std::string field;  // e.g. "/joints/2/link/mass_kg", or relative: "approx/dis_m"
  std::string what;   // e.g. "must be in (0, 10] m/s (got 1e+09)"
  std::string text() const { return field + ": " + what; }
};
using Problem = std::optional<FieldProblem>;

}  // namespace rds
