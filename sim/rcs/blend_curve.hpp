#pragma once
// The blend contour of a look-ahead fly-by (issue #13): between curve A (ending at the corner P) and curve B
// (starting at P), from A's point at distance d before P to B's point at distance d after it, by spatial
// superposition — the geometric counterpart of blend.hpp's superposition in time. With σ ∈ [0, 2d] and a
// symmetric weight W(σ) rising from 0 to 1 (W(2d − σ) = 1 − W(σ), W' = 0 at both ends):
//   x(σ) = A(L_A − d + g_A(σ)) + B(g_B(σ)) − P,   g_A' = 1 − W,   g_B' = W,   g_A(2d) = g_B(2d) = d
// so x' = (1 − W)·t_A + W·t_B and x'' = W'·(t_B − t_A) + (1 − W)²·κ_A + W²·κ_B. Properties:
//   - position, tangent and curvature match A at the entry and B at the exit (G2: the command stays C2);
//   - collinear curves give the straight line itself, at unit speed in σ (no slow-down, exact length);
//   - |x − P| ≤ (d − g_A) + g_B ≤ d, since g_B ≤ g_A for a symmetric weight: the contour stays inside
//     the zone of radius d (C_DIS);
//   - A and B are only evaluated on themselves (no extrapolation past an end);
//   - the orientation is composed the same way: R = R_A(L_A − d + g_A)·R_P⁻¹·R_B(g_B).
// The weight is chosen so that between two lines the contour is a clothoid pair (curvature rising linearly
// along the path to the middle, then falling): of all G2 contours turning by φ over a length L it has the
// smallest largest |dκ/ds| (4φ/L²), which sets the normal jerk v³·|dκ/ds| at a corner (blend_curve.cpp).
// A curvature-continuous contour into an arc must overshoot the arc's curvature somewhere (it starts lower
// and has to end on the arc at the same place); the tests measure by how much. The contour is
// reparametrised by arc length (a Gauss–Legendre table, Newton on the inverse).
#include <vector>

#include "sim/rcs/path_curve.hpp"

namespace rds {

class BlendCurve {
 public:
  // d > 0, d ≤ A.length() and d ≤ B.length(); A's end equals B's start. Refuses a reversal (the tangents
  // opposed within 1°: the contour would need unbounded curvature) with a false from valid().
  BlendCurve(const PathCurve& A, const PathCurve& B, double d);

  bool valid() const { return valid_; }
  double zone() const { return d_; }                 // d [m]
  double length() const { return table_s_.back(); }  // arc length of the contour [m]
  // Largest curvature κ [1/m] and |dκ/ds| [1/m²] over the arc-length range [lo, hi] of the contour (on a
  // grid of 256 intervals, the grid points around the range included): at path speed v the normal
  // acceleration is v²·κ and the normal jerk v³·|dκ/ds|.
  double curvature_max(double lo = 0, double hi = 1e300) const;
  double curvature_rate_max(double lo = 0, double hi = 1e300) const;
  double deflection() const { return deflection_; }  // angle between the tangents at P [rad]

  PathPoint at(double s) const;  // s ∈ [0, length()] by arc length (clamped)
  Quat orientation(double s) const;

 private:
  struct Parts {  // at one σ: W, dW/dσ, g_A, g_B and the points of A and B they give
    double W, dW, g_A, g_B;
    PathPoint a, b;
  };
  void make_weight();
  Parts parts(double sigma) const;
  double speed(double sigma) const;  // |dx/dσ|
  double length_between(double lo, double hi) const;
  double sigma_of(double s) const;
  PathCurve A_, B_;
  double grid_max(const std::vector<double>& values, double lo, double hi) const;
  double d_ = 0, deflection_ = 0;
  std::vector<double> kappa_, dkappa_;  // κ at s_k = k·length/256; |dκ/ds| between s_k and s_k+1
  bool valid_ = true;
  Quat R_P_inv_;
  Vec3 P_ = Vec3::Zero();        // the corner (A's end), evaluated once: at() runs every IPO cycle
  std::vector<double> table_s_;  // arc length at σ_k = k·2d/N
  std::vector<double> w_sigma_, w_, w_rate_, w_int_;  // the weight table: σ, W, dW/dσ, ∫W dσ
};

// The same spatial superposition in joint space, for a look-ahead chain of PTP motions (each a straight
// line in joint space): between line A (unit direction u_A, ending at the corner q_P) and line B (u_B from
// q_P), with σ ∈ [0, 2d] and the weight of the clothoid pair between two lines, W = T(σ/2d) (T below):
//   q(σ) = q_P − (d − g_A)·u_A + g_B·u_B,   g_B = ∫W dσ,  g_A = σ − g_B,
//   dq/dσ = (1 − W)·u_A + W·u_B,  d²q/dσ² = W'·(u_B − u_A),  d³q/dσ³ = W''·(u_B − u_A),
//   |W'| ≤ 1/d,  |W''| = 1/d².
// σ itself is the chain's path parameter here (the Euclidean joint distance on the lines; inside the blend
// |dq/dσ| < 1, which the axis bounds account for): dq/dσ is u_A at the entry and u_B at the exit and
// d²q/dσ² is 0 at both, so the path speed carries over and the command stays C2. q − q_P is a convex
// combination of −d·u_A and d·u_B: each axis stays within d·max(|u_A|, |u_B|) of the corner, inside the
// joint box of the three points. Every derivative is a closed form, so the look-ahead needs no probe
// margin here; any two directions blend, a reversal included (the axes pass through rest smoothly).
class JointBlend {
 public:
  JointBlend(const VecX& q_P, const VecX& u_A, const VecX& u_B, double d);

  double length() const { return 2 * d_; }  // in σ
  // q, dq/dσ and d²q/dσ² at σ (clamped to [0, 2d]).
  void at(double sigma, VecX& q, VecX& q_s, VecX& q_ss) const;
  // Per axis the largest |dq/dσ|, |d²q/dσ²| and |d³q/dσ³| over σ ∈ [lo, hi] (exact: dq/dσ is monotone
  // between its ends, |W'| a triangle, |W''| constant).
  void bounds(double lo, double hi, VecX& q_s, VecX& q_ss, VecX& q_sss) const;

 private:
  VecX q_P_, u_A_, u_B_;
  double d_ = 0;
};

// The clothoid pair's turning as a fraction of the whole, T(x) for x = s/length ∈ [0, 1] (κ rises linearly
// to the middle and falls back), and T'(x).
double clothoid_turned(double x);
double clothoid_turning_rate(double x);

}  // namespace rds
