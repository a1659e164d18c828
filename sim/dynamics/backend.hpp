#pragma once
// The dynamics backends a session or a command can run on, by name ("ode", "reference", "none").
#include <array>
#include <memory>
#include <optional>
#include <string_view>

#include "sim/core/enum_names.hpp"
#include "sim/core/expected.hpp"
#include "sim/dynamics/ode_dynamics.hpp"

namespace rds {

enum class DynamicsBackend : int {
  Ode = 0,        // the Open Dynamics Engine world (the product's backend)
  Reference = 1,  // the Eigen Newton-Euler reference (ABA + RK4)
  None = 2,       // kinematic only: no arm is simulated, actual = command (a bare RCS module)
};
inline constexpr std::array<EnumName<DynamicsBackend>, 3> kDynamicsBackendNames = {{
    {DynamicsBackend::Ode, "ode"},
    {DynamicsBackend::Reference, "reference"},
    {DynamicsBackend::None, "none"},
}};
inline std::string_view to_string(DynamicsBackend b) {
  return name_in(kDynamicsBackendNames, b);
}
inline std::optional<DynamicsBackend> parse_dynamics_backend(std::string_view name) {
  return value_in(kDynamicsBackendNames, name);
}

// Ode → OdeDynamics with `ode`, Reference → NewtonEulerDynamics; None has no dynamics (an error).
Expected<std::unique_ptr<Dynamics>> make_dynamics(DynamicsBackend backend, RobotModelPtr model,
                                                  const OdeOptions& ode = {});

}  // namespace rds
