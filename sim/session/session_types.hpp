#pragma once
// The values the session's services take and give (docs/rrs-services.md): statuses, the modal selections,
// the options INITIALIZE takes and one GET_NEXT_STEP's output. The wire (idl/) maps these one to one.
#include <array>
#include <cstdint>

#include "sim/core/enum_names.hpp"
#include "sim/core/types.hpp"
#include "sim/dynamics/backend.hpp"
#include "sim/rcs/interpolator.hpp"

namespace rds {

// Stable numbers (docs/rrs-services.md): ≥ 0 success, < 0 failure.
enum class RrsStatus : int {
  Ok = 0,
  FinalStep = 1,  // GET_NEXT_STEP: the last target given is reached (the robot stands; steps go on holding)
  NeedMoreData = 2,  // GET_NEXT_STEP: no step; the current motion flies by and needs the next target
  WrongState = -1,   // e.g. GET_NEXT_STEP before SET_INITIAL_POSITION
  InvalidArgument = -2,
  MotionRefused = -3,  // the interpolator refused the target (message says why)
  // GET_NEXT_STEP: the simulated arm failed — its message's code says how (following error, non-finite or
  // runaway state, solver failure: 211–215); the session needs RESET or SET_INITIAL_POSITION.
  SimulationFailed = -4,
  // Beyond the session (docs/wire.md): set by rds-server (−10x) and by the client library (−20x).
  UnknownSession = -101,  // no such session on this server (never opened, terminated or reclaimed)
  NotOwner = -102,        // the session belongs to another client
  ServerFull = -103,      // the server hosts as many sessions as its capacity
  BadRequest = -104,      // malformed: an unknown service, an enumeration value out of range
  UnknownModel = -105,    // INITIALIZE: no model of that name in the server's model directory
  ShuttingDown = -106,    // the server is stopping: the call was not run
  InternalError = -107,   // the session threw; it is left failed (the server goes on)
  Busy = -108,            // the session is streaming: only STOP_STREAM, GET_MESSAGE and TERMINATE
  UnknownJob = -109,      // no such job in the server's queue (never submitted, or deleted)
  NoJobQueue = -110,      // the job services: this server has no job queue (started without --data)
  StoreFailed = -111,     // the job store could not read or write (its file and SQLite's reason)
  Timeout = -201,         // no reply within the call's timeout (the server is still there)
  ServerLost = -202,      // the server went away (its liveliness was lost) before replying
  NoServer = -203,        // no server discovered (or not the one asked for)
};
inline constexpr std::array<EnumName<RrsStatus>, 21> kRrsStatusNames = {{
    {RrsStatus::Ok, "ok"},
    {RrsStatus::FinalStep, "final step"},
    {RrsStatus::NeedMoreData, "need more data"},
    {RrsStatus::WrongState, "wrong state"},
    {RrsStatus::InvalidArgument, "invalid argument"},
    {RrsStatus::MotionRefused, "motion refused"},
    {RrsStatus::SimulationFailed, "simulation failed"},
    {RrsStatus::UnknownSession, "unknown session"},
    {RrsStatus::NotOwner, "not owner"},
    {RrsStatus::ServerFull, "server full"},
    {RrsStatus::BadRequest, "bad request"},
    {RrsStatus::UnknownModel, "unknown model"},
    {RrsStatus::ShuttingDown, "server shutting down"},
    {RrsStatus::InternalError, "internal error"},
    {RrsStatus::Busy, "busy"},
    {RrsStatus::UnknownJob, "unknown job"},
    {RrsStatus::NoJobQueue, "no job queue"},
    {RrsStatus::StoreFailed, "store failed"},
    {RrsStatus::Timeout, "timeout"},
    {RrsStatus::ServerLost, "server lost"},
    {RrsStatus::NoServer, "no server"},
}};
inline std::string_view to_string(RrsStatus s) {
  return name_in(kRrsStatusNames, s);
}

// SELECT_TARGET_TYPE (RRS leaves the numbers to the module; these are RDS's). SET_NEXT_TARGET carries joints
// and/or a pose: which of them counts.
enum class TargetType : int {
  AsGiven = 0,    // joints when given, else the pose (the default)
  Joint = 1,      // the joints; a target without joints is refused
  Cartesian = 2,  // the pose; joints alone are converted by forward kinematics (keeping their Status/Turn)
  CircVia = 3,    // this call's position is the next CIRC's auxiliary point; the type before stays selected
};

// SELECT_FLYBY_CRITERIA / SET_FLYBY_CRITERIA_PARAMETER / CANCEL_FLYBY_CRITERIA: KUKA's approximation criteria
// (RDS's numbers). One Cartesian criterion is in force at a time (for LIN/CIRC), C_PTP beside it (for PTP).
enum class FlybyCriterion : int {
  Distance = 1,     // C_DIS [m], default 0.01
  Velocity = 2,     // C_VEL, fraction of the programmed path speed, default 0.5
  Orientation = 3,  // C_ORI [rad], default 10°
  Ptp = 4,          // C_PTP, fraction of each axis's half distance, default 0.5
};

// SELECT_POINT_ACCURACY: when a motion that ends with an exact stop (no fly-by) counts as done.
enum class PointAccuracy : int {
  Ipo = 0,     // when the command reaches the target (the interpolator's end; the default)
  Coarse = 1,  // then also every axis's following error inside the coarse window (default 1e-3 rad)
  Fine = 2,    // the same with the fine window (default 1e-4 rad)
};
inline constexpr std::array<EnumName<PointAccuracy>, 3> kPointAccuracyNames = {{
    {PointAccuracy::Ipo, "ipo"},
    {PointAccuracy::Coarse, "coarse"},
    {PointAccuracy::Fine, "fine"},
}};
inline std::string_view to_string(PointAccuracy a) {
  return name_in(kPointAccuracyNames, a);
}

// The message code of a simulation failure (RcsCode 211–215), by the dynamics' or control loop's status.
constexpr RcsCode simulation_failure_code(Status s) {
  switch (s) {
    case Status::FollowingError:
      return RcsCode::FollowingErrorExceeded;
    case Status::NonFinite:
      return RcsCode::StateNonFinite;
    case Status::Diverged:
      return RcsCode::StateRunaway;
    case Status::SolverFailed:
      return RcsCode::SolverFailed;
    default:  // InvalidInput: a state out of range at a step's start
      return RcsCode::StateOutOfRange;
  }
}

struct SessionOptions {
  DynamicsBackend dynamics = DynamicsBackend::Ode;  // None: kinematic only, actual = command
  PlannerSettings planner;                          // IPO cycle, overrides, strict mode, budgets
  // [s] largest control + dynamics step (timing.hpp: each IPO cycle is split into ceil(ipo_cycle /
  // substep_max) equal substeps). At 0.25 ms the simulated joints stay within 1e-4 rad (Puma) / 3e-4 rad
  // (KR 16) of a 0.1 ms run while moving; 1 ms is 4× faster and 6× less accurate (docs/rrs-services.md,
  // "Substep").
  double substep_max = 2.5e-4;
  // [rad], every axis; 0 = per axis 2·q̇_max/K_PP, twice the lag of the P position loop at full speed
  // (without velocity feed-forward the axis trails its command by q̇/K_PP).
  double following_error_max = 0;
  // The command velocity into the position loop's output (docs/control.md), as industrial controllers run
  // their axes; off: the paper's bare P-PI cascade, where each axis trails its command by q̇/K_PP.
  bool velocity_feedforward = true;
};

struct StepOutput {
  RrsStatus status = RrsStatus::Ok;
  double elapsed_s = 0;  // simulated time since SET_INITIAL_POSITION
  int target_id = 0;     // the motion being executed
  VecX q_cmd;            // RCS command at the end of the cycle [rad]
  Iso3 X_cmd = Iso3::Identity();
  VecX q_act, qd_act;  // simulated joints [rad], [rad/s]
  Iso3 X_act = Iso3::Identity();
  VecX tau_motor;                               // motor torques at the end of the cycle [N·m], motor side
  VecX following_error;                         // q_cmd − q_act [rad]
  uint64_t torque_saturated = 0, at_limit = 0;  // axis bits during the cycle
  int messages = 0;                             // queued for GET_MESSAGE
};

// One control substep, as Session::set_substep_observer reports it (references into the session: valid
// during the call).
struct SubstepSample {
  double t = 0;            // [s] session clock at the substep's end
  int motion = 0;          // the motion being executed (its target id)
  const VecX& q_cmd;       // the position loop's set-point (fine interpolation) [rad]
  const VecX& q_act;       // simulated joints [rad] (kinematic only: the set-point)
  const VecX& qd_act;      // [rad/s]
  const VecX& tau_motor;   // motor side [N·m] (kinematic only: zeros)
  uint64_t saturated = 0;  // axis bits: torque-saturated in this substep
};

}  // namespace rds
