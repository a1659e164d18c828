#pragma once
// The look-ahead of the RCS interpolator (issue #13) for the smooth planner: consecutive motions flown
// through form a chain — one geometric path with one path-speed profile along it (lookahead.hpp). Two kinds:
//   - Path: LIN/CIRC with C_DIS — the motions' curves, trimmed, joined by curvature-continuous blend
//     contours (BlendCurve); the speed is lowered where the path or the axes need it: a blend's curvature
//     (v²·κ ≤ acc_cp, v³·|dκ/ds| ≤ jerk_cp), an arc (v ≤ √(acc_cp·R)), the orientation speed, or the axes'
//     velocity, acceleration and jerk along the path (probed by IK when a motion is added).
//   - Joints: PTP with C_PTP — each PTP a straight line in joint space (all axes in step: the line's speed,
//     acceleration and jerk are the lowest any axis allows along it), joined by JointBlend contours; the path
//     parameter is the Euclidean joint distance [rad], and every axis bound is exact. The criterion C_PTP
//     sets the zone: d = C_PTP/2 of the shorter motion, so each axis has at most C_PTP/2 of its distance
//     left when the blend starts, as in the superposition fly-by.
// A straight chain moves like one motion.
//
// Receding horizon: the robot never goes faster than it could stop within the motions known ahead, at most
// `lookahead_depth` of them (KUKA's advance run); next() answers NeedMoreData while fewer are known and the
// chain is open. When the window changes (a motion added, the next motion begun, the chain closed) the
// plan is replaced at the next instant where its acceleration is 0 (the new plan starts from that speed with
// a = 0, so the command stays C2); until then the old plan, which stops inside the old window, holds.
//
// Samples are made one IPO cycle at a time (IK at the cycle for a path), not when a motion is added. The
// chain ends at rest exactly at the end of its last motion; that instant is generally between two IPO
// cycles, and the sample at the next cycle is the end point at rest.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sim/rcs/blend_curve.hpp"
#include "sim/rcs/cartesian_sampler.hpp"
#include "sim/rcs/interpolator_types.hpp"
#include "sim/rcs/lookahead.hpp"
#include "sim/rcs/motion_spec.hpp"

namespace rds {

// The axis limits a chain plans with [rad/s, rad/s², rad/s³] (nq each).
struct AxisCaps {
  VecX qd, qdd, qddd;
};

class LookaheadChain {
 public:
  enum class Space { Path, Joints };  // LIN/CIRC in Cartesian space, PTP in joint space

  // A chain starts at rest at q_start, on IPO cycle c0 of the program clock.
  LookaheadChain(const RobotModel& model, const InverseKinematics& ik, const PlannerSettings& settings,
                 const VecX& q_start, long c0, Space space = Space::Path);

  // The chain `spec` starts, if any (look-ahead on; a smooth LIN/CIRC with C_DIS, a smooth PTP with C_PTP).
  static std::optional<Space> starts(const MotionSpec& spec, const PlannerSettings& settings);
  // Can `spec` continue a chain of this space (smooth LIN/CIRC without C_VEL/C_ORI; smooth PTP)?
  static bool continues(const MotionSpec& spec, Space space);
  Space space() const { return space_; }

  // NotHere: the motion cannot join (zero path length), or it meets a one-motion chain (Joints: any
  // chain) at a sharp corner; the interpolator then plans it whole and it is flown into by superposition
  // (a one-motion chain's motion is planned whole too).
  enum class Added { Yes, Refused, NotHere };
  // Adds motion `spec` (1-based `index`) at the end of the chain; its timing goes to timing[slot] as it
  // runs. A motion without fly-by closes the chain.
  Added add(const MotionSpec& spec, int index, std::vector<RcsMessage>& messages,
            std::vector<MotionTiming>& timing);
  // Closes the chain: its last motion ends in an exact stop.
  void close();
  bool closed() const { return closed_; }
  bool done() const { return done_; }
  // The sample of the next IPO cycle (cycle() + 1 afterwards): Ok, Final (the chain's last sample, at rest)
  // or NeedMoreData (no sample: the look-ahead window is not filled).
  IpoStatus next(IpoSample& out, std::vector<RcsMessage>& messages, std::vector<MotionTiming>& timing);
  long cycle() const { return cycle_; }
  // Path left from the last sample (cycle()) to the chain's end [m; Joints: rad] (a closed chain: to its
  // last motion's end), and the last motion's whole length.
  double path_left() const;
  double last_length() const { return motions_.empty() ? 0.0 : motions_.back().length; }
  int last_index() const { return motions_.empty() ? 0 : motions_.back().index; }
  const MotionSpec& last_spec() const { return motions_.back().spec; }
  const VecX& q_start() const { return q_start_; }
  // One open motion and no sample made: the chain can be undone and its motion planned another way.
  bool dissolvable() const { return motions_.size() == 1 && !closed_ && cycle_ == c0_; }
  std::string last_name() const;                // "motion 3 (LIN)"
  const VecX& q_end() const { return q_end_; }  // the last motion's end joints [rad]

 private:
  struct Motion {
    MotionSpec spec;
    int index = 0, slot = 0;  // 1-based program index; its entry in the timing list
    double length = 0;        // along its own path [m; Joints: rad]
    PathCurve curve;          // Path
    VecX q_a, u;              // Joints: the line q_a + s·u (|u| = 1) from its start joints
    AxisCaps axes;            // Joints: its axis limits (speeds, overrides)
    double v_max = 0;         // programmed path speed × override [m/s; Joints: rad/s]
    double v_geometry = 0;    // what a sharp corner is judged against: Path, the programmed speed with its
                              // orientation speed and arc radius; Joints, the pace the PTP reaches alone
    ProfileLimits cartesian;  // Path: acc_cp, jerk_cp (and the orientation's) with the overrides
    ProfileLimits path;       // … and what the axes leave on this motion's body
    // Joints: its body's limits while it is the chain's open end, with half the jerk: it may be handed
    // over to a superposition fly-by, where its jerk and the next motion's add up (a PTP planned whole
    // for a fly-by has half its jerk too). Path: `path`.
    ProfileLimits path_open;
    double zone_in = 0, zone = 0;  // blend distances at its start and end (0: none)
    double peak = 0;               // the path speed it reached
  };
  struct Piece {
    int motion = 0;             // a body: its motion; a blend: the motion before it
    int blend = -1;             // index into blends_ / joint_blends_; -1: the body of `motion`
    double s0 = 0, length = 0;  // along the chain
    double v_max = 0;
    double a = 0, j = 0;  // the path's acceleration and jerk limits on it
    double offset = 0;    // a blend part: where it starts along the contour
  };
  struct Span {  // a plan in force from t0 [s, program clock], starting at chain position s0
    ChainPlan plan;
    double t0 = 0, s0 = 0;
  };
  struct Probe;
  struct Candidate;  // a motion being added, before it is taken (lookahead_chain_add.cpp)
  static Probe probe(const RobotModel& model, const InverseKinematics& ik,
                     const std::function<Iso3(double s)>& pose, double length, const VecX& seed);
  Added prepare_path(const MotionSpec& spec, int index, std::vector<RcsMessage>& messages, Candidate& c);
  Added prepare_joints(const MotionSpec& spec, int index, std::vector<RcsMessage>& messages, Candidate& c);
  void join(Candidate& c, std::vector<RcsMessage>& messages, std::vector<MotionTiming>& timing);
  std::string speed_text(double v, double programmed) const;  // "0.12 m/s (programmed 0.3 m/s)"
  double max_zone(const Motion& m) const;  // the largest zone its criterion allows at its end
  double body_end(int k) const;  // where motion k's body ends along its curve (provisional while open)
  void fit_last_body();          // the last body's length to body_end (after an add or close); re-plan
  double window_end() const;     // chain position the current plan stops at
  const Piece& piece_at(double s) const;
  Iso3 pose_at(double s) const;                                    // Path
  void joints_at(double s, VecX& q, VecX& q_s, VecX& q_ss) const;  // Joints: q and its derivatives in s
  std::optional<SampleFault> sample(double t, IpoSample& out);
  MotionSample path_at(double t) const;  // s, v, a along the chain at program time t
  int motion_at(double s) const;         // the motion a sample at s belongs to (the next one in a blend)
  bool replan(double t_star);  // false: no new plan from the state at t_star (the one in force holds)
  void finish_motion(int k, std::vector<RcsMessage>& messages, std::vector<MotionTiming>& timing, double t);

  const RobotModel& model_;
  const InverseKinematics& ik_;
  PlannerSettings settings_;
  Space space_;
  AxisCaps model_caps_;  // Path: the model's axis limits with the probes' margin
  std::vector<Motion> motions_;
  std::vector<Piece> pieces_;             // body 0, blend 0, body 1, ... (a stop junction has no blend piece)
  std::vector<BlendCurve> blends_;        // Path
  std::vector<JointBlend> joint_blends_;  // Joints
  std::vector<Span> spans_;  // the plan in force and the one before it (the sampler's differences reach back)
  CartesianSampler sampler_;
  VecX q_start_, q_end_;
  long c0_ = 0, cycle_ = 0;
  int cur_ = 0;  // motion being run
  bool closed_ = false, dirty_ = true, done_ = false;
};

}  // namespace rds
