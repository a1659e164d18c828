#pragma once
// What the two files of the look-ahead chain share (lookahead_chain.cpp: the plan and the samples;
// lookahead_chain_add.cpp: adding a motion): the probes' bounds and a motion being added. Not a public
// header.
#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "sim/rcs/lookahead_chain.hpp"

namespace rds::lookahead_detail {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTiny = 1e-12;  // [m], [s]
constexpr int kBlendParts = 8;   // a blend contour is planned as this many parts, each with its limit

inline Iso3 pose_of(const Vec3& x, const Quat& r) {
  Iso3 X = Iso3::Identity();
  X.translation() = x;
  X.linear() = r.toRotationMatrix();
  return X;
}

// A speed limit and what sets it (empty: the programmed speed).
struct Bound {
  double v = kInf;
  std::string why;
  void cap(double value, const std::string& reason) {
    if (value < v) v = value, why = reason;
  }
};

}  // namespace rds::lookahead_detail

namespace rds {

// Per axis the largest |dq/ds|, |d²q/ds²| and |d³q/ds³| over a piece of the chain [rad/m, rad/m², rad/m³;
// Joints: per rad of path], and what the axis limits make of them. Joint velocity is q_s·v, acceleration
// q_s·a + q_ss·v², jerk q_s·j + 3·q_ss·v·a + q_sss·v³.
struct LookaheadChain::Probe {
  VecX q_s, q_ss, q_sss;
  VecX q_end;  // the joints at the piece's end
  std::optional<SampleFault> fault;

  // The piece's speed limit: q_s·v within qd, q_ss·v² within half of qdd and q_sss·v³ within 80 % of qddd
  // (the rest is the path's: path_limits).
  lookahead_detail::Bound speed(const AxisCaps& caps, const std::vector<std::string>& names) const;
  // The path acceleration and jerk the axes leave at path speed v (the piece's limit, the highest speed it
  // is run at). q̈ = q_s·s̈ + q_ss·ṡ²: s̈ gets what q_ss·v² leaves. q⃛ = q_s·s⃛ + 3·q_ss·ṡ·s̈ + q_sss·ṡ³: of what
  // q_sss·v³ leaves, half to 3·q_ss·v·s̈ and half to s⃛ (all to s⃛ on a straight joint line, q_ss = 0).
  ProfileLimits path_limits(const AxisCaps& caps, double v) const;
};

// A motion being added: everything add() finds out before it decides to take it.
struct LookaheadChain::Candidate {
  Motion m;
  lookahead_detail::Bound body;           // its body's speed limit
  std::optional<BlendCurve> blend;        // Path: the contour from the motion before
  std::optional<JointBlend> joint_blend;  // Joints: …
  bool has_blend() const { return blend || joint_blend; }
  double d = 0;  // the blend's zone [m; Joints: rad]
  std::array<lookahead_detail::Bound, lookahead_detail::kBlendParts> parts;  // each blend part's limit
  std::array<ProfileLimits, lookahead_detail::kBlendParts> part_path;        // … its path a and j
  lookahead_detail::Bound slowest;                                           // the lowest of the parts
  VecX q_end;                                                                // its end joints
  std::vector<RcsMessage> notes;  // warnings, kept only if the motion is taken
  void note(RcsCode code, const std::string& text, int about) {
    notes.push_back({Severity::Warning, code, text, about});
  }
};

}  // namespace rds
