#pragma once
// OdeDynamics: the robot as an Open Dynamics Engine 0.16 world (one per session): a body per link at its COM,
// hinge joints on the DH axes, gravity, hard end stops at the position limits, a payload body welded to the
// flange.
//
// Drives (docs/dynamics.md §ODE): per axis one AMotor row makes ODE apply the armature and viscous torque
// −A·q̈ − B·q̇ implicitly (A = i²·J_m, B = i²·B_m, link side): a damper of coefficient A/h + B towards the
// speed the rotor carries over, so the reflected rotor inertia is exact for any speed and never asserts the
// way a rotor body + transmission joint does. Coulomb friction |i|·Tc± is a second AMotor row (Vel = 0,
// FMax = |i|·Tc±) near rest, which holds the joint without chatter, and an explicit torque while the joint
// moves too fast for friction to stop it within two steps. Drive torques are clipped to ±|i|·τ_motor,max.
#include <memory>
#include <vector>

#include "sim/core/expected.hpp"
#include "sim/dynamics/dynamics.hpp"

struct dxWorld;
struct dxBody;
struct dxJoint;
struct dxThreadingImplementation;

namespace rds {

struct OdeOptions {
  enum class Stepper { Step, QuickStep };
  Stepper stepper = Stepper::Step;  // dWorldStep (direct LCP) or dWorldQuickStep (iterative)
  int quickstep_iterations = 50;
  double max_step = 2.5e-4;  // [s] largest ODE substep (docs/dynamics.md: accuracy vs step), ≥ max_step_min
  static constexpr double max_step_min = 1e-6;
  double erp = 0.2;    // constraint error reduction
  double cfm = 1e-10;  // constraint force mixing
};

class OdeDynamics final : public Dynamics {
 public:
  static constexpr double kMaxSubsteps = 1e5;  // ODE substeps one step() may take (bounded work per call)
  // Builds the world; fails with a message naming the link when ODE cannot take the model.
  static Expected<std::unique_ptr<OdeDynamics>> create(RobotModelPtr model, const OdeOptions& options = {});
  ~OdeDynamics() override;
  OdeDynamics(const OdeDynamics&) = delete;
  OdeDynamics& operator=(const OdeDynamics&) = delete;

  std::string_view name() const override { return "ode"; }
  // q̈ at (q, q̇) under τ, measured on the ODE world after its constraint stabilisation has settled (a short
  // run of tiny steps arranged to pass through the requested state).
  Status forward(const VecX& q, const VecX& qd, const VecX& tau, VecX& qdd) override;
  Status step(RobotState& state, const VecX& tau, double dt) override;
  Status set_payload(const Payload& payload) override;
  DynamicsOptions& options() override { return options_; }
  const std::string& error_message() const override { return message_; }
  const OdeOptions& ode_options() const { return ode_; }

  // Puts every body exactly at (q, q̇), dropping any constraint drift.
  void place(const VecX& q, const VecX& qd);

 private:
  OdeDynamics(RobotModelPtr model, const OdeOptions& options);
  Status build();
  void apply_drives(double h, const VecX& tau_applied);
  void read_joints();
  void update_stops();
  Status run(const VecX& tau_applied, double h, int steps, double time);

  RobotModelPtr model_;
  OdeOptions ode_;
  DynamicsOptions options_;
  std::string message_;

  dxWorld* world_ = nullptr;
  // The world's own stepping "threading" (single-threaded): ODE's default one is shared by every world and
  // not thread-safe, so two sessions stepping on two server threads would corrupt it.
  dxThreadingImplementation* threading_ = nullptr;
  std::vector<dxBody*> bodies_;     // (nq) link i at its COM
  std::vector<dxJoint*> hinges_;    // (nq)
  std::vector<dxJoint*> armature_;  // (nq) AMotor: −A·q̈ − B·q̇
  std::vector<dxJoint*> coulomb_;   // (nq) AMotor: Vel 0, FMax |i|·Tc
  dxBody* payload_body_ = nullptr;
  dxJoint* payload_joint_ = nullptr;
  Payload payload_;

  VecX q_, qd_;                    // joint state read back from the bodies (unwrapped)
  std::vector<double> hinge_ref_;  // q at which the hinge angle is zero
  std::vector<Mat3> rx_;           // Rx(α_i) of each DH row, for reading q back (constant)
  bool in_sync_ = false;           // the world holds the last state handed out
  RobotState last_;
  VecX tau_applied_;
};

}  // namespace rds
