#include "sim/dynamics/ode_dynamics.hpp"

#include <ode/ode.h>

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "sim/core/pose.hpp"
#include "sim/dynamics/drive_terms.hpp"
#include "sim/dynamics/state_check.hpp"
#include "sim/kinematics/forward_kinematics.hpp"

namespace rds {
namespace {

// ODE reports internal errors through handlers that must not return (ODE aborts after them); RDS turns them
// into an exception caught at the step boundary, so a bad world ends its own simulation, never the process.
struct OdeFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

[[noreturn]] void throw_ode_error(int num, const char* msg, va_list ap) {
  char text[512];
  std::vsnprintf(text, sizeof text, msg, ap);
  throw OdeFailure("ODE error " + std::to_string(num) + ": " + text);
}

thread_local std::string ode_last_message;  // ODE's non-fatal messages (e.g. LCP warnings), kept for reports

void keep_ode_message(int num, const char* msg, va_list ap) {
  char text[512];
  std::vsnprintf(text, sizeof text, msg, ap);
  ode_last_message = "ODE message " + std::to_string(num) + ": " + text;
}

void ensure_ode_ready() {
  static std::once_flag once;
  std::call_once(once, [] {
    dInitODE2(0);
    dSetErrorHandler(throw_ode_error);
    dSetDebugHandler(throw_ode_error);
    dSetMessageHandler(keep_ode_message);
  });
  thread_local bool allocated = false;
  if (!allocated) allocated = dAllocateODEDataForThread(dAllocateMaskAll) != 0;
}

void to_ode(const Mat3& R, dMatrix3 out) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out[4 * r + c] = R(r, c);
    out[4 * r + 3] = 0;
  }
}

Mat3 from_ode(const dReal* R) {
  Mat3 M;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) M(r, c) = R[4 * r + c];
  return M;
}

Vec3 vec(const dReal* v) {
  return {v[0], v[1], v[2]};
}

constexpr double kStopMargin = 3.0;  // [rad] stops farther than this from the hinge zero are left open
constexpr double kRezero = 1.0;  // [rad] re-zero a hinge once it turned this far, so stops stay in (−π, π)
constexpr double kLimitTol = 1e-4;  // [rad] within this of a limit counts as resting on the stop

}  // namespace

OdeDynamics::OdeDynamics(RobotModelPtr model, const OdeOptions& options)
    : model_(std::move(model)), ode_(options), q_(VecX::Zero(model_->nq)), qd_(VecX::Zero(model_->nq)) {}

OdeDynamics::~OdeDynamics() {
  if (world_) {
    dWorldSetStepThreadingImplementation(world_, nullptr, nullptr);
    dWorldDestroy(world_);  // destroys the bodies and joints too
  }
  if (threading_) dThreadingFreeImplementation(threading_);
}

Expected<std::unique_ptr<OdeDynamics>> OdeDynamics::create(RobotModelPtr model, const OdeOptions& options) {
  if (!(options.max_step >= OdeOptions::max_step_min && options.max_step <= 1) ||
      !(options.erp > 0 && options.erp <= 1) || !(options.cfm >= 0) || options.quickstep_iterations < 1)
    return Error{
        "ODE options: need max_step in [1e-6, 1] s, 0 < erp <= 1, cfm >= 0, quickstep_iterations >= 1"};
  ensure_ode_ready();
  std::unique_ptr<OdeDynamics> d(new OdeDynamics(std::move(model), options));
  try {
    if (d->build() != Status::Ok) return Error{d->message_};
  } catch (const OdeFailure& e) {
    return Error{std::string("building the ODE world: ") + e.what()};
  }
  return d;
}

Status OdeDynamics::build() {
  const RobotModel& m = *model_;
  world_ = dWorldCreate();
  threading_ = dThreadingAllocateSelfThreadedImplementation();
  if (!threading_) {
    message_ = "ODE could not allocate the world's stepping";
    return Status::SolverFailed;
  }
  dWorldSetStepThreadingImplementation(world_, dThreadingImplementationGetFunctions(threading_), threading_);
  dWorldSetGravity(world_, m.gravity.x(), m.gravity.y(), m.gravity.z());
  dWorldSetERP(world_, ode_.erp);
  dWorldSetCFM(world_, ode_.cfm);
  dWorldSetAutoDisableFlag(world_, 0);
  dWorldSetQuickStepNumIterations(world_, ode_.quickstep_iterations);
  for (int i = 0; i < m.nq; ++i) {
    const LinkInertial& L = m.links[i];
    dMass mass;
    dMassSetParameters(&mass, L.mass, 0, 0, 0, L.inertia(0, 0), L.inertia(1, 1), L.inertia(2, 2),
                       L.inertia(0, 1), L.inertia(0, 2), L.inertia(1, 2));
    if (!dMassCheck(&mass)) {
      message_ =
          "link of axis " + m.joint_names[i] + ": ODE cannot take its mass/inertia (dMassCheck failed)";
      return Status::InvalidInput;
    }
    dBodyID b = dBodyCreate(world_);
    dBodySetMass(b, &mass);
    dBodySetFiniteRotationMode(b, 1);  // exact rotation update for fast-turning links
    bodies_.push_back(b);
    dBodyID parent = i == 0 ? nullptr : bodies_[i - 1];
    dJointID hinge = dJointCreateHinge(world_, nullptr);
    dJointAttach(hinge, b, parent);
    hinges_.push_back(hinge);
    for (auto* rows : {&armature_, &coulomb_}) {
      dJointID motor = dJointCreateAMotor(world_, nullptr);
      dJointAttach(motor, b, parent);
      dJointSetAMotorMode(motor, dAMotorUser);
      dJointSetAMotorNumAxes(motor, 1);
      rows->push_back(motor);
    }
    dJointSetHingeParam(hinge, dParamBounce, 0);
    dJointSetHingeParam(hinge, dParamStopERP, 0.5);
    dJointSetHingeParam(hinge, dParamStopCFM, 1e-9);
  }
  hinge_ref_.assign(m.nq, 0.0);
  for (int i = 0; i < m.nq; ++i)
    rx_.push_back(Eigen::AngleAxisd(m.dh[i].alpha, Vec3::UnitX()).toRotationMatrix());
  tau_applied_ = VecX::Zero(m.nq);
  place(m.home, VecX::Zero(m.nq));
  return Status::Ok;
}

void OdeDynamics::place(const VecX& q, const VecX& qd) {
  const RobotModel& m = *model_;
  std::vector<Iso3> X_0i;
  link_frames(m, q, X_0i);
  std::vector<Vec3> axis(m.nq), point(m.nq);
  for (int j = 0; j < m.nq; ++j) {
    const JointAxis a = joint_axis(m, X_0i, j);
    axis[j] = m.base.linear() * a.direction;
    point[j] = m.base * a.point;
  }
  auto set_body = [&](dBodyID b, const Iso3& X_W, const Vec3& com, int last_joint) {
    const Vec3 p = X_W * com;
    Vec3 w = Vec3::Zero(), v = Vec3::Zero();
    for (int j = 0; j <= last_joint; ++j) {
      w += axis[j] * qd[j];
      v += axis[j].cross(p - point[j]) * qd[j];
    }
    dMatrix3 R;
    to_ode(X_W.linear(), R);
    dBodySetPosition(b, p.x(), p.y(), p.z());
    dBodySetRotation(b, R);
    dBodySetLinearVel(b, v.x(), v.y(), v.z());
    dBodySetAngularVel(b, w.x(), w.y(), w.z());
  };
  for (int i = 0; i < m.nq; ++i) set_body(bodies_[i], m.base * X_0i[i + 1], m.links[i].com, i);
  if (payload_body_) set_body(payload_body_, m.base * X_0i.back(), payload_.com, m.nq - 1);
  for (int i = 0; i < m.nq; ++i) {  // anchors, axes and hinge zeros at this configuration
    dJointSetHingeAnchor(hinges_[i], point[i].x(), point[i].y(), point[i].z());
    dJointSetHingeAxis(hinges_[i], axis[i].x(), axis[i].y(), axis[i].z());
    for (dJointID motor : {armature_[i], coulomb_[i]})
      dJointSetAMotorAxis(motor, 0, 1, axis[i].x(), axis[i].y(), axis[i].z());
    hinge_ref_[i] = q[i];
  }
  if (payload_joint_) dJointSetFixed(payload_joint_);
  q_ = q;
  qd_ = qd;
  in_sync_ = false;
}

Status OdeDynamics::set_payload(const Payload& payload) {
  if (auto bad = validate_payload(payload)) {
    message_ = *bad;
    return Status::InvalidInput;
  }
  ensure_ode_ready();
  if (payload_body_) {  // replace: the old body and weld go, the flange keeps its own mass only
    dJointDestroy(payload_joint_);
    dBodyDestroy(payload_body_);
    payload_joint_ = nullptr;
    payload_body_ = nullptr;
  }
  payload_ = payload;
  if (payload.mass > 0) {
    dMass mass;
    // A point mass still needs a tiny rotational inertia in ODE; 1e-9 kg·m² changes no torque above 1e-8 N·m.
    const double eps = 1e-9;
    dMassSetParameters(&mass, payload.mass, 0, 0, 0, payload.inertia(0, 0) + eps, payload.inertia(1, 1) + eps,
                       payload.inertia(2, 2) + eps, payload.inertia(0, 1), payload.inertia(0, 2),
                       payload.inertia(1, 2));
    if (!dMassCheck(&mass)) {
      message_ = "payload: ODE cannot take its mass/inertia (dMassCheck failed)";
      return Status::InvalidInput;
    }
    payload_body_ = dBodyCreate(world_);
    dBodySetMass(payload_body_, &mass);
    payload_joint_ = dJointCreateFixed(world_, nullptr);
    dJointAttach(payload_joint_, payload_body_, bodies_.back());
  }
  place(q_, qd_);  // puts the payload body on the flange and welds it there
  return Status::Ok;
}

void OdeDynamics::read_joints() {
  const RobotModel& m = *model_;
  for (int i = 0; i < m.nq; ++i) {
    const Mat3 R_p = i == 0 ? m.base.linear() : from_ode(dBodyGetRotation(bodies_[i - 1]));
    const Mat3 R_c = from_ode(dBodyGetRotation(bodies_[i]));
    const Vec3 w_p = i == 0 ? Vec3::Zero() : vec(dBodyGetAngularVel(bodies_[i - 1]));
    const Vec3 w_c = vec(dBodyGetAngularVel(bodies_[i]));
    const Mat3& Rx = rx_[i];
    const Mat3 R_rel = R_p.transpose() * R_c;
    // Standard DH: R_rel = Rz(θ)·Rx(α); modified: R_rel = Rx(α)·Rz(θ).
    const bool standard = m.convention == DhConvention::Standard;
    const Mat3 Rz = standard ? Mat3(R_rel * Rx.transpose()) : Mat3(Rx.transpose() * R_rel);
    const double q_raw = std::atan2(Rz(1, 0), Rz(0, 0)) - m.dh[i].theta_offset;
    q_[i] += wrap_to_pi(q_raw - q_[i]);
    const Vec3 axis = standard ? Vec3(R_p.col(2)) : Vec3(R_c.col(2));
    qd_[i] = (w_c - w_p).dot(axis);
  }
}

void OdeDynamics::update_stops() {
  const RobotModel& m = *model_;
  for (int i = 0; i < m.nq; ++i) {
    dJointID h = hinges_[i];
    if (std::fabs(q_[i] - hinge_ref_[i]) > kRezero) {  // new hinge zero here, so the stops stay representable
      dVector3 axis;
      dJointGetHingeAxis(h, axis);
      dJointSetHingeAxis(h, axis[0], axis[1], axis[2]);
      hinge_ref_[i] = q_[i];
    }
    // Attached (child, parent) with the joint's own axis, ODE's hinge angle is q − ref (and the AMotor's
    // speed is q̇): measured, and held by the end-stop tests.
    double lo = m.limits[i].q_min - hinge_ref_[i], hi = m.limits[i].q_max - hinge_ref_[i];
    if (lo < -kStopMargin) lo = -dInfinity;
    if (hi > kStopMargin) hi = dInfinity;
    dJointSetHingeParam(h, dParamLoStop, lo);
    dJointSetHingeParam(h, dParamHiStop, hi);
  }
}

void OdeDynamics::apply_drives(double h, const VecX& tau) {
  const RobotModel& m = *model_;
  for (int i = 0; i < m.nq; ++i) {
    const DriveParams& d = m.drives[i];
    dJointAddHingeTorque(hinges_[i], tau[i]);
    // Armature + viscous, implicit: λ = (vel − q̇⁺)/cfm = −A·(q̇⁺ − q̇)/h − B·q̇⁺.
    const double A = options_.armature ? d.armature() : 0.0, B = options_.friction ? d.viscous_link() : 0.0;
    const double k = A / h + B;
    if (k > 0) {
      dJointSetAMotorParam(armature_[i], dParamVel, (A / h) * qd_[i] / k);
      dJointSetAMotorParam(armature_[i], dParamFMax, dInfinity);
      dJointSetAMotorParam(armature_[i], dParamCFM, 1.0 / k);
    } else {
      dJointSetAMotorParam(armature_[i], dParamFMax, 0);
    }
    // Coulomb, |i|·Tc on the side of the motion (at rest: of the drive torque). While the joint is fast
    // enough that friction alone could not stop it within two steps even against the armature, it is an
    // explicit torque; near rest it is a constraint row (Vel 0, FMax |i|·Tc) that holds the joint without
    // chatter. The row costs ODE ~4 µs per step for six axes, so it is only there when needed.
    double tc = 0, row = 0;
    if (options_.friction && options_.coulomb) {
      const bool positive = qd_[i] > 1e-9 || (std::fabs(qd_[i]) <= 1e-9 && tau[i] >= 0);
      tc = d.abs_ratio() * (positive ? d.coulomb_positive : -d.coulomb_negative);
      if (A > 0 && std::fabs(qd_[i]) > 2 * tc * h / A)
        dJointAddHingeTorque(hinges_[i], positive ? -tc : tc);
      else
        row = tc;
    }
    dJointSetAMotorParam(coulomb_[i], dParamVel, 0);
    dJointSetAMotorParam(coulomb_[i], dParamFMax, row);
  }
  // The tool wrench: the environment pushes back on the flange with −w (w given in the flange frame).
  if (options_.tool_wrench.any()) {
    dBodyID flange = bodies_.back();
    const Mat3 R = from_ode(dBodyGetRotation(flange));
    const Vec3 origin = vec(dBodyGetPosition(flange)) - R * m.links.back().com;
    const Vec3 f = -R * options_.tool_wrench.head<3>(), n = -R * options_.tool_wrench.tail<3>();
    dBodyAddForceAtPos(flange, f.x(), f.y(), f.z(), origin.x(), origin.y(), origin.z());
    dBodyAddTorque(flange, n.x(), n.y(), n.z());
  }
}

Status OdeDynamics::run(const VecX& tau, double h, int steps, double time) {
  for (int k = 0; k < steps; ++k) {
    update_stops();
    apply_drives(h, tau);
    if (ode_.stepper == OdeOptions::Stepper::Step)
      dWorldStep(world_, h);
    else
      dWorldQuickStep(world_, h);
    read_joints();
    if (const Status s = check_state(*model_, q_, qd_, time + (k + 1) * h, message_); s != Status::Ok)
      return s;
  }
  return Status::Ok;
}

Status OdeDynamics::step(RobotState& s, const VecX& tau, double dt) {
  if (const Status st = check_step_input(*model_, s.q, s.qd, tau, dt, s.time, message_); st != Status::Ok)
    return st;
  ensure_ode_ready();
  const uint64_t saturated = apply_motor_torque_limit(*model_, tau, tau_applied_);
  const double n = std::ceil(dt / ode_.max_step - 1e-9);  // a step's work is bounded: never cast a huge n
  if (!(n <= kMaxSubsteps)) {
    message_ = "at t = " + std::to_string(s.time) + " s: a step of " + std::to_string(dt) + " s would take " +
               std::to_string(n) + " ODE substeps (at most " + std::to_string(kMaxSubsteps) + ")";
    return Status::InvalidInput;
  }
  const int steps = std::max(1, static_cast<int>(n));
  try {
    if (!in_sync_ || s.time != last_.time || s.q != last_.q || s.qd != last_.qd) place(s.q, s.qd);
    in_sync_ = false;
    if (const Status st = run(tau_applied_, dt / steps, steps, s.time); st != Status::Ok) return st;
  } catch (const OdeFailure& e) {
    std::ostringstream os;
    os << "at t = " << s.time << " s: " << e.what();
    message_ = os.str();
    return Status::SolverFailed;
  }
  s.qdd = (qd_ - s.qd) / dt;
  s.q = q_;
  s.qd = qd_;
  s.time += dt;
  s.torque_saturated = saturated;
  s.at_limit = limit_mask(*model_, s.q, kLimitTol);
  last_ = s;
  in_sync_ = true;
  return Status::Ok;
}

Status OdeDynamics::forward(const VecX& q, const VecX& qd, const VecX& tau, VecX& qdd) {
  if (const Status st = check_step_input(*model_, q, qd, tau, 1.0, 0.0, message_); st != Status::Ok)
    return st;
  ensure_ode_ready();
  // ODE enforces hinges at the velocity level and lets position drift correction supply the centripetal
  // terms, so its very first step from an exact state misses them. Run K tiny steps (the stabilisation
  // settles in a few dozen) from a start state chosen — by three shooting corrections — so that step K passes
  // through (q, q̇), and take the central difference of q̇ around it.
  constexpr double h = 1e-6;
  constexpr int K = 80;
  VecX q0 = q - qd * (K * h), qd0 = qd, qd_before(q.size());
  try {
    for (int iteration = 0; iteration < 4; ++iteration) {
      place(q0, qd0);
      if (Status st = run(tau, h, K - 1, 0.0); st != Status::Ok) return st;
      qd_before = qd_;
      if (Status st = run(tau, h, 1, 0.0); st != Status::Ok) return st;
      const VecX q_K = q_, qd_K = qd_;
      if (Status st = run(tau, h, 1, 0.0); st != Status::Ok) return st;
      qdd = (qd_ - qd_before) / (2 * h);
      q0 += q - q_K;
      qd0 += qd - qd_K;
    }
  } catch (const OdeFailure& e) {
    message_ = e.what();
    in_sync_ = false;
    return Status::SolverFailed;
  }
  in_sync_ = false;
  return qdd.allFinite() ? Status::Ok : Status::NonFinite;
}

}  // namespace rds
