#pragma once
// One virtual robot controller (the paper's section 6): the RCS interpolator (sim/rcs) plans and emits an
// IPO sample per cycle, the fine interpolator feeds the cascade controller (sim/control) at every control
// substep, and a dynamics backend (ODE or the reference) moves the arm — or nothing does, in kinematic-only
// mode, like a bare RCS module. This is the in-process form of the RRS services (docs/rrs-services.md) that
// rds-server maps one-to-one. Every service returns a status; a failure also queues a message for
// GET_MESSAGE and leaves the session as it was.
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "sim/control/closed_loop.hpp"
#include "sim/dynamics/dynamics.hpp"
#include "sim/rcs/interpolator.hpp"
#include "sim/rcs/ptp.hpp"
#include "sim/session/path_player.hpp"
#include "sim/session/session_types.hpp"
#include "sim/session/timing.hpp"

namespace rds {

// Every check INITIALIZE runs on machine data — its values (validate_model) and each axis's control design
// (model_gains) — so `rds model check` can run the same: the gains, or "<json pointer>: <what>".
Expected<std::vector<CascadeGains>> check_machine_data(const RobotModel& model);

class Session {
 public:
  // INITIALIZE: the controller's gains come from the model file (its gains or design choices). The session
  // object is the handle; its versions are rrs_version (the RRS interface: RRS-I) and robot_stamp().software.
  static constexpr int rrs_version = 1;
  static Expected<std::unique_ptr<Session>> initialize(RobotModelPtr model, const SessionOptions& options);

  RrsStatus set_initial_position(const VecX& q);        // at rest; restarts the program clock and a
                                                        // failed simulation
  RrsStatus set_next_target(const MotionSpec& motion);  // a complete motion (what `rds simulate` sends)

  // The RRS way: modal settings, then targets. SET_NEXT_TARGET takes the motion type, speeds, planner and
  // fly-by criterion selected so far; a CIRC takes two targets, the auxiliary point first.
  RrsStatus select_motion_type(MotionType type);                   // SELECT_MOTION_TYPE (PTP, LIN, CIRC)
  RrsStatus select_planner(ProfileKind planner);                   // SELECT_PLANNER (beyond RRS)
  RrsStatus set_cartesian_position_speed(double m_per_s);          // SET_CARTESIAN_POSITION_SPEED
  RrsStatus set_cartesian_position_acceleration(double m_per_s2);  // SET_CARTESIAN_POSITION_ACCELERATION
  RrsStatus set_cartesian_orientation_speed(double rad_per_s);     // SET_CARTESIAN_ORIENTATION_SPEED
  RrsStatus set_joint_speed_fraction(double fraction);             // PTP: of every axis's limit, (0, 1]
  RrsStatus set_joint_acceleration_fraction(double fraction);
  RrsStatus set_joint_speeds(const VecX& fractions);         // SET_JOINT_SPEEDS: one per axis, (0, 1]
  RrsStatus set_joint_accelerations(const VecX& fractions);  // SET_JOINT_ACCELERATIONS
  RrsStatus set_joint_jerks(const VecX& fractions);          // SET_JOINT_JERKS (smooth planner)
  RrsStatus set_override_speed(double fraction);             // SET_OVERRIDE_SPEED, for motions planned next
  RrsStatus select_flyby_mode(bool on);                      // SELECT_FLYBY_MODE
  RrsStatus set_flyby_criteria_parameter(FlybyCriterion c, double value);  // SET_FLYBY_CRITERIA_PARAMETER
  RrsStatus select_flyby_criteria(
      FlybyCriterion c);  // SELECT_FLYBY_CRITERIA (a Cartesian one replaces the last)
  RrsStatus cancel_flyby_criteria(FlybyCriterion c);  // CANCEL_FLYBY_CRITERIA of one
  RrsStatus cancel_flyby_criteria();                  // ... of all
  // The three above in one call: the criteria given in `criterion` get its values and are selected.
  RrsStatus set_flyby_criterion(const Approx& criterion);
  RrsStatus select_target_type(TargetType type, const Target& position = {});  // SELECT_TARGET_TYPE
  // SELECT_POINT_ACCURACY / SET_POINT_ACCURACY_PARAMETER (window [rad], [1e-12, 0.1]). A stop that does not
  // get inside its window within settle_timeout_s goes on with warning 106.
  RrsStatus select_point_accuracy(PointAccuracy accuracy);
  RrsStatus set_point_accuracy_parameter(PointAccuracy accuracy, double window_rad);
  static constexpr double settle_timeout_s = 2.0;
  RrsStatus set_next_target(int target_id, const Target& target);  // SET_NEXT_TARGET
  int current_target_id() const { return last_.motion; }           // GET_CURRENT_TARGETID

  // Identification and kinematics (no state needed).
  struct RobotStamp {
    std::string manipulator, controller, software;
  };
  RobotStamp robot_stamp() const;                                   // GET_ROBOT_STAMP
  const VecX& home_joint_position() const { return model_->home; }  // GET_HOME_JOINT_POSITION [rad]
  // GET_FORWARD_KINEMATIC: the TCP in the world for joints q, with KUKA Status/Turn.
  RrsStatus forward_kinematic(const VecX& q, Iso3& X_WT, int& status, int& turn);
  // GET_INVERSE_KINEMATIC: joints for a TCP pose (optionally in a given Status/Turn), nearest to `seed`.
  RrsStatus inverse_kinematic(const Target& pose, const VecX& seed, VecX& q);
  // SET_INTERPOLATION_TIME: the IPO cycle [s]; only while no motion is queued.
  RrsStatus set_interpolation_time(double ipo_cycle);
  // GET_RCS_DATA / MODIFY_RCS_DATA: machine data and controller settings by parameter id, as text
  // ("ipo_cycle_s", "override_speed", "A2.K_PP", "A2.qd_max_rad_s", … — rcs_parameter_ids() lists them in
  // GET_RCS_DATA's first/next order). Writable ones change only while no motion is queued.
  struct RcsParameter {
    std::string id, contents;
    bool writable = false;
  };
  std::vector<std::string> rcs_parameter_ids() const;
  RrsStatus get_rcs_data(const std::string& id, RcsParameter& out);
  RrsStatus modify_rcs_data(const std::string& id, const std::string& contents);
  // SELECT_DYNAMICS (beyond RRS): ODE, the reference or none, while no motion is queued; the arm continues
  // from where it stands.
  RrsStatus select_dynamics(DynamicsBackend dynamics);
  // SELECT_WORK_FRAMES: the robot base in the world and the TCP in the flange frame, while no motion is
  // queued (targets given afterwards are in the new frames).
  RrsStatus select_work_frames(const Iso3& X_WB, const Iso3& X_FT);
  // STOP_MOTION: the robot slows down on its path to a stop (the run-time override ramps to 0 over
  // 2·max_k |q̇_k|/q̈_max,k, at least 50 ms); CONTINUE_MOTION: back to full speed the same way; CANCEL_MOTION:
  // stop on the path, then the queued motions are dropped and the robot stands where it stopped.
  RrsStatus stop_motion();
  RrsStatus continue_motion();
  RrsStatus cancel_motion();
  // RESET: drops the queued motions and messages; the robot stands at its last command position.
  RrsStatus reset();
  // TERMINATE: the session takes no further calls (wrong state) and releases its dynamics. RESET after a
  // simulation failure brings it back (the robot at rest on its last command, the clock at 0; settings are
  // kept).
  void terminate();
  // SET_TCP_WRENCH (beyond RRS): the wrench [fx fy fz mx my mz] the tool exerts on its surroundings at the
  // TCP, in TCP axes [N, N·m] (e.g. a process force); no effect without dynamics.
  RrsStatus set_tcp_wrench(const Vec6& wrench);
  RrsStatus get_next_step(StepOutput& out);  // one IPO cycle
  // Beyond RRS, in this process only: every control substep of GET_NEXT_STEP reports the position loop's
  // set-point and the arm's state, for traces finer than the IPO cycle (the ISO 9283 runner measures at the
  // position-loop rate, as a laser tracker would; 19 mm lie between IPO samples at 1.6 m/s). Empty: none.
  void set_substep_observer(std::function<void(const SubstepSample&)> observer) {
    substep_observer_ = std::move(observer);
  }
  RrsStatus finish_program();  // no more targets: a pending fly-by stops exactly
  // SET_PAYLOAD_PARAMETER: a rigid load on the flange (COM and inertia in flange axes); no effect without
  // dynamics.
  RrsStatus set_payload(const Payload& payload);
  // GET_MESSAGE: the oldest message not yet fetched.
  std::optional<RcsMessage> get_message();
  int message_count() const { return static_cast<int>(messages_.size()); }
  // The newest message queued (the one a failed call just queued), left in the queue; nullptr: none.
  const RcsMessage* newest_message() const { return messages_.empty() ? nullptr : &messages_.back(); }
  uint64_t messages_queued() const { return messages_total_; }  // ever queued (a failure adds one)
  // The newest message if one was queued since messages_queued() was `before` and is still queued, else
  // nullptr. (GET_MESSAGE takes the oldest, so a queue that is not empty ends with the last one queued.) A
  // call may queue one and fetch it itself: START_STREAM's runner does, for its error text, and the wire
  // fuzzer found the server then reading the empty queue.
  const RcsMessage* message_since(uint64_t before) const {
    return messages_total_ > before ? newest_message() : nullptr;
  }
  // The queue keeps the newest this many messages (a client that never fetches them cannot grow it).
  static constexpr size_t kMaxQueuedMessages = 1000;
  const RobotModel& model() const { return *model_; }
  const SessionOptions& options() const { return options_; }
  const CycleTiming& timing() const { return timing_; }

 private:
  Session(RobotModelPtr model, const SessionOptions& options, std::vector<CascadeGains> gains);
  RrsStatus fail(RrsStatus s, const std::string& text);
  void queue_message(RcsMessage m);
  enum class Needs {
    Session,
    Position,
    Idle
  };  // what a service needs: a live session, an initial
      // position, no motion queued (implies a live session)
  std::optional<RrsStatus> wrong_state(const char* service, Needs needs);
  bool settling_due(const IpoSample& next) const;  // an exact stop the point accuracy must wait for
  bool in_position() const;
  bool settled();  // in position, or given up after settle_timeout_s (warning 106), for the current stop
  bool read_rcs_data(const std::string& id, RcsParameter& out) const;  // false: no such parameter
  RrsStatus modify_cycle(const std::string& id, double value);
  RrsStatus modify_planner_count(const std::string& id, double value);
  RrsStatus set_in_range(const char* service, double x, double lo, double hi, const char* unit,
                         double& field);
  RrsStatus set_joint_fractions(const char* service, const VecX& fractions, VecX MotionSpeeds::*each);
  void collect_messages();
  RrsStatus advance(const IpoSample& target, StepOutput& out);
  void observe_kinematic(const IpoSample& target);  // the substeps without dynamics, for the observer
  bool busy() const { return interpolator_ && interpolator_->busy(); }
  double stop_ramp() const;
  void restart_at(const VecX& q);  // a fresh interpolator and player at rest on q, the clock running on
  void rebuild_loop(const RobotState& state);
  std::string make_world();  // dynamics_ for options_.dynamics and model_, with payload and wrench; "" = ok
  // make_world after a change of options_ or model_; when it fails, `undo` reverts the change and the old
  // world comes back. Either way the control loop goes on from the arm's state. "" = ok, else why it failed.
  std::string remake_world(const std::function<void()>& undo);
  RobotModelPtr model_;
  InverseKinematics ik_;
  SessionOptions options_;
  std::vector<CascadeGains> gains_;
  std::unique_ptr<Dynamics> dynamics_;
  std::unique_ptr<Interpolator> interpolator_;
  std::unique_ptr<PathPlayer> player_;  // plays interpolator_'s samples at the run-time rate
  bool cancel_when_stopped_ = false;
  double clock_base_ = 0;  // real time [s] = clock_base_ + cycles_·ipo_cycle
  long cycles_ = 0;
  std::unique_ptr<ClosedLoop> loop_;
  IpoSample last_;     // the previous IPO sample (start of the fine interpolation)
  JointCommand fine_;  // the position loop's set-point (a member: GET_NEXT_STEP allocates nothing for it)
  MotionSpec modal_;   // what SET_NEXT_TARGET(id, target) builds on
  bool flyby_on_ = false;
  double flyby_value_[5] = {0, 0.01, 0.5, 10 * kDegToRad, 0.5};  // by FlybyCriterion
  std::optional<FlybyCriterion> cartesian_criterion_;            // selected for LIN/CIRC
  bool ptp_criterion_ = false;                                   // C_PTP selected for PTP
  Approx selected_criteria() const;
  std::optional<Target> circ_via_;  // the first of a CIRC's two targets
  TargetType target_type_ = TargetType::AsGiven;
  PointAccuracy accuracy_ = PointAccuracy::Ipo;
  double window_[3] = {0, 1e-3, 1e-4};  // [rad] by PointAccuracy
  std::optional<IpoSample> held_;       // the next motion's first sample while the axes settle
  IpoStatus held_status_ = IpoStatus::Ok;
  double settling_since_ = -1;  // [s] clock time the current settling began (< 0: none)
  bool stop_settled_ = false;   // the current stop is done with (in position or timed out)
  CycleTiming timing_;
  size_t seen_ = 0;      // interpolator messages already queued
  bool failed_ = false;  // GET_NEXT_STEP failed (SimulationFailed) until RESET / SET_INITIAL_POSITION
  bool terminated_ = false;
  Payload payload_;
  Vec6 tcp_wrench_ = Vec6::Zero();
  std::function<void(const SubstepSample&)> substep_observer_;
  JointCommand observed_;  // the set-point the observer is shown
  std::deque<RcsMessage> messages_;
  uint64_t messages_total_ = 0;
};

}  // namespace rds
