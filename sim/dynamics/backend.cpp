#include "sim/dynamics/backend.hpp"

#include "sim/dynamics/newton_euler.hpp"

namespace rds {

Expected<std::unique_ptr<Dynamics>> make_dynamics(DynamicsBackend backend, RobotModelPtr model,
                                                  const OdeOptions& ode) {
  switch (backend) {
    case DynamicsBackend::Reference:
      return std::unique_ptr<Dynamics>(std::make_unique<NewtonEulerDynamics>(model));
    case DynamicsBackend::Ode: {
      auto d = OdeDynamics::create(std::move(model), ode);
      if (!d) return Error{d.error()};
      return std::unique_ptr<Dynamics>(std::move(d).value());
    }
    case DynamicsBackend::None:
      break;
  }
  return Error{"dynamics backend \"" + std::string(to_string(backend)) + "\" simulates no arm"};
}

}  // namespace rds
