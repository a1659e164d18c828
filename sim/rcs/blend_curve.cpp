#include "sim/rcs/blend_curve.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace rds {
namespace {

// Arc-length table intervals over σ ∈ [0, 2d]: near a reversal |dx/dσ| falls to cos(φ/2) and back within
// the contour, and 128 intervals left arc-length errors that showed as path jerk (2.4× jerk_cp at a 170°
// blend of 0.8 mm, random smooth case 584); 512 keep it within the limit.
constexpr int kTable = 512;
constexpr int kKappaGrid = 256;  // curvature samples along the contour (its change: their differences)

constexpr int kWeightGrid = 256;  // the weight table's intervals in ŝ

}  // namespace

// T(ŝ) = ∫ of the triangle 4·min(ŝ, 1 − ŝ).
double clothoid_turned(double x) {
  return x <= 0.5 ? 2 * x * x : 1 - 2 * (1 - x) * (1 - x);
}
double clothoid_turning_rate(double x) {
  return x <= 0.5 ? 4 * x : 4 * (1 - x);
}

BlendCurve::BlendCurve(const PathCurve& A, const PathCurve& B, double d) : A_(A), B_(B), d_(d) {
  const Vec3 tA = A.at(A.length()).t, tB = B.at(0).t;
  deflection_ = std::acos(std::clamp(tA.dot(tB), -1.0, 1.0));
  valid_ = d > 0 && deflection_ < kPi - kDegToRad;
  R_P_inv_ = A.orientation_end().conjugate();
  P_ = A.end();
  table_s_.assign(kTable + 1, 0.0);
  if (!valid_) return;
  make_weight();
  const double h = 2 * d / kTable;
  for (int k = 0; k < kTable; ++k) table_s_[k + 1] = table_s_[k] + length_between(k * h, (k + 1) * h);
  const double ds = length() / kKappaGrid;
  for (int k = 0; k <= kKappaGrid; ++k) {
    kappa_.push_back(at(k * ds).kappa.norm());
    if (k > 0) dkappa_.push_back(std::fabs(kappa_[k] - kappa_[k - 1]) / ds);
  }
}

double BlendCurve::grid_max(const std::vector<double>& values, double lo, double hi) const {
  if (values.empty()) return 0;
  const double ds = length() / kKappaGrid;
  const int last = static_cast<int>(values.size()) - 1;
  const int k0 = std::clamp(static_cast<int>(std::floor(lo / ds)), 0, last);
  const int k1 = std::clamp(static_cast<int>(std::ceil(std::min(hi, length()) / ds)), k0, last);
  return *std::max_element(values.begin() + k0, values.begin() + k1 + 1);
}

double BlendCurve::curvature_max(double lo, double hi) const {
  return grid_max(kappa_, lo, hi);
}

double BlendCurve::curvature_rate_max(double lo, double hi) const {
  return grid_max(dkappa_, lo, hi);
}

// Between two lines the direction of x' = (1 − W)·a + W·b is at θ from a where (1 − W) : W =
// sin(φ − θ) : sin θ, so W(θ) = sin θ / (sin θ + sin(φ − θ)), dW/dθ = sin φ / (sin θ + sin(φ − θ))², and
// ds/dσ = |x'| = g(W). Asking θ(s) = φ·T(s/L) fixes W along s; σ(ŝ) = L·∫ dŝ/g and the total 2d give L.
// The table holds σ, W, dW/dσ and ∫W dσ at ŝ_k; W is a cubic Hermite in σ between them. The weight is
// symmetric (W(φ − θ) = 1 − W(θ)), so ∫W over [0, 2d] is d (normalised exactly). Along arcs the same
// weight is used: the contour is then close to, not exactly, a clothoid pair.
void BlendCurve::make_weight() {
  const double phi = deflection_, cos_phi = std::cos(phi);
  auto weight_of = [&](double x, double& dW_dx, double& g) {
    double W;
    if (phi < 1e-6) {
      W = clothoid_turned(x), dW_dx = clothoid_turning_rate(x);
    } else {
      const double th = phi * clothoid_turned(x), den = std::sin(th) + std::sin(phi - th);
      W = std::sin(th) / den;
      dW_dx = std::sin(phi) / (den * den) * phi * clothoid_turning_rate(x);
    }
    g = std::sqrt((1 - W) * (1 - W) + W * W + 2 * W * (1 - W) * cos_phi);
    return W;
  };
  const int n = kWeightGrid;
  std::vector<double> W(n + 1), dW_dx(n + 1), g(n + 1), q(2 * n + 1);
  for (int k = 0; k <= 2 * n; ++k) {  // 1/g at half steps for Simpson's rule
    double dw, gk;
    weight_of(k / (2.0 * n), dw, gk);
    q[k] = 1 / gk;
  }
  std::vector<double> Q(n + 1, 0.0);  // ∫0^ŝ_k dŝ/g
  for (int k = 0; k < n; ++k) Q[k + 1] = Q[k] + (q[2 * k] + 4 * q[2 * k + 1] + q[2 * k + 2]) / (6.0 * n);
  const double L = 2 * d_ / Q[n];
  w_sigma_.resize(n + 1), w_.resize(n + 1), w_rate_.resize(n + 1), w_int_.assign(n + 1, 0.0);
  for (int k = 0; k <= n; ++k) {
    w_[k] = weight_of(static_cast<double>(k) / n, dW_dx[k], g[k]);
    w_sigma_[k] = L * Q[k];
    w_rate_[k] = dW_dx[k] * g[k] / L;  // dW/dσ = dW/dŝ · dŝ/dσ
  }
  for (int k = 0; k < n; ++k) {  // exact integral of the Hermite cubic
    const double h = w_sigma_[k + 1] - w_sigma_[k];
    w_int_[k + 1] = w_int_[k] + h * (w_[k] + w_[k + 1]) / 2 + h * h * (w_rate_[k] - w_rate_[k + 1]) / 12;
  }
  const double norm = d_ / w_int_[n];
  for (double& v : w_int_) v *= norm;
}

BlendCurve::Parts BlendCurve::parts(double sigma) const {
  sigma = std::clamp(sigma, 0.0, 2 * d_);
  const auto it = std::upper_bound(w_sigma_.begin(), w_sigma_.end(), sigma);
  const int k = std::clamp(static_cast<int>(it - w_sigma_.begin()) - 1, 0, kWeightGrid - 1);
  const double h = w_sigma_[k + 1] - w_sigma_[k], x = (sigma - w_sigma_[k]) / h;
  const double x2 = x * x, x3 = x2 * x, x4 = x3 * x;
  const double W = (2 * x3 - 3 * x2 + 1) * w_[k] + (x3 - 2 * x2 + x) * h * w_rate_[k] +
                   (-2 * x3 + 3 * x2) * w_[k + 1] + (x3 - x2) * h * w_rate_[k + 1];
  const double dW = ((6 * x2 - 6 * x) * w_[k] + (3 * x2 - 4 * x + 1) * h * w_rate_[k] +
                     (-6 * x2 + 6 * x) * w_[k + 1] + (3 * x2 - 2 * x) * h * w_rate_[k + 1]) /
                    h;
  const double I =
      w_int_[k] + h * ((x - x3 + x4 / 2) * w_[k] + (x2 / 2 - 2 * x3 / 3 + x4 / 4) * h * w_rate_[k] +
                       (x3 - x4 / 2) * w_[k + 1] + (-x3 / 3 + x4 / 4) * h * w_rate_[k + 1]);
  const double g_A = sigma - I;
  return {W, dW, g_A, I, A_.at(A_.length() - d_ + g_A), B_.at(I)};
}

double BlendCurve::speed(double sigma) const {
  const Parts p = parts(sigma);
  return ((1 - p.W) * p.a.t + p.W * p.b.t).norm();
}

// ∫|x'| dσ over [lo, hi] by three-point Gauss–Legendre: |x'| is a smooth function of σ.
double BlendCurve::length_between(double lo, double hi) const {
  static constexpr std::array<double, 3> node = {-0.7745966692414834, 0.0, 0.7745966692414834};
  static constexpr std::array<double, 3> w = {5.0 / 9, 8.0 / 9, 5.0 / 9};
  double sum = 0;
  for (int i = 0; i < 3; ++i) sum += w[i] * speed(0.5 * (lo + hi) + 0.5 * (hi - lo) * node[i]);
  return 0.5 * (hi - lo) * sum;
}

double BlendCurve::sigma_of(double s) const {
  s = std::clamp(s, 0.0, length());
  const auto it = std::upper_bound(table_s_.begin(), table_s_.end(), s);
  const int k = std::clamp(static_cast<int>(it - table_s_.begin()) - 1, 0, kTable - 1);
  const double h = 2 * d_ / kTable, s0 = table_s_[k], s1 = table_s_[k + 1];
  double sigma = (k + (s1 > s0 ? (s - s0) / (s1 - s0) : 0.0)) * h;
  for (int n = 0; n < 3; ++n)  // Newton on the table's own quadrature: ∫ from σ_k to σ of |x'| = s − s_k
    sigma -= (s0 + length_between(k * h, sigma) - s) / speed(sigma);
  return std::clamp(sigma, 0.0, 2 * d_);
}

PathPoint BlendCurve::at(double s) const {
  const Parts p = parts(sigma_of(s));
  const Vec3 x1 = (1 - p.W) * p.a.t + p.W * p.b.t;  // dx/dσ
  const Vec3 x2 = p.dW * (p.b.t - p.a.t) + (1 - p.W) * (1 - p.W) * p.a.kappa + p.W * p.W * p.b.kappa;
  const double v = x1.norm();
  const Vec3 t = x1 / v;
  return {p.a.x + p.b.x - P_, t, (x2 - x2.dot(t) * t) / (v * v)};
}

Quat BlendCurve::orientation(double s) const {
  const Parts p = parts(sigma_of(s));
  return (A_.orientation(A_.length() - d_ + p.g_A) * R_P_inv_ * B_.orientation(p.g_B)).normalized();
}

JointBlend::JointBlend(const VecX& q_P, const VecX& u_A, const VecX& u_B, double d)
    : q_P_(q_P), u_A_(u_A), u_B_(u_B), d_(d) {}

void JointBlend::at(double sigma, VecX& q, VecX& q_s, VecX& q_ss) const {
  const double x = std::clamp(sigma / (2 * d_), 0.0, 1.0), y = 1 - x;
  // ∫0^x T: 2x³/3 up to the middle, then by the symmetry T(1 − x) = 1 − T(x).
  const double G = x <= 0.5 ? 2 * x * x * x / 3 : 0.5 - y + 2 * y * y * y / 3;
  const double W = clothoid_turned(x), g_B = 2 * d_ * G, g_A = 2 * d_ * x - g_B;
  q = q_P_ - (d_ - g_A) * u_A_ + g_B * u_B_;
  q_s = (1 - W) * u_A_ + W * u_B_;
  q_ss = clothoid_turning_rate(x) / (2 * d_) * (u_B_ - u_A_);
}

void JointBlend::bounds(double lo, double hi, VecX& q_s, VecX& q_ss, VecX& q_sss) const {
  const double x0 = std::clamp(lo / (2 * d_), 0.0, 1.0), x1 = std::clamp(hi / (2 * d_), x0, 1.0);
  const double W0 = clothoid_turned(x0), W1 = clothoid_turned(x1);
  q_s = ((1 - W0) * u_A_ + W0 * u_B_).cwiseAbs().cwiseMax(((1 - W1) * u_A_ + W1 * u_B_).cwiseAbs());
  const double peak = clothoid_turning_rate(std::clamp(0.5, x0, x1));  // the triangle's top in [x0, x1]
  const VecX du = (u_B_ - u_A_).cwiseAbs();
  q_ss = peak / (2 * d_) * du;
  q_sss = du / (d_ * d_);  // |T''| = 4 in x, over (2d)²
}

}  // namespace rds
