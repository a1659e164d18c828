#include "sim/control/design.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sim/dynamics/crba.hpp"

namespace rds {
namespace {

std::string text(const char* format, double a, double b = 0) {
  char buf[200];
  std::snprintf(buf, sizeof buf, format, a, b);
  return buf;
}

Expected<int> check_plant(const AxisPlant& p) {
  if (!(p.J > 0) || !std::isfinite(p.J))
    return Error{text("the plant inertia J must be > 0 kg·m², got %g", p.J)};
  if (!(p.D > 0) || !std::isfinite(p.D))
    return Error{text("the plant's viscous friction D must be > 0 N·m·s/rad (T = J/D), got %g", p.D)};
  if (p.i == 0 || !std::isfinite(p.i)) return Error{"the gear ratio must be finite and non-zero"};
  return 0;
}

// Orders complex roots: real parts ascending, then imaginary parts ascending (stable output).
template <size_t N>
std::array<std::complex<double>, N> sorted(std::array<std::complex<double>, N> r) {
  std::sort(r.begin(), r.end(),
            [](auto a, auto b) { return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag(); });
  return r;
}

template <size_t N>
std::array<std::complex<double>, N> roots(
    const std::array<double, N>& c) {  // s^N + c[N−1]·s^(N−1) + … + c[0]
  Eigen::Matrix<double, N, N> C = Eigen::Matrix<double, N, N>::Zero();
  for (size_t k = 1; k < N; ++k) C(k, k - 1) = 1;
  for (size_t k = 0; k < N; ++k) C(k, N - 1) = -c[k];
  const auto ev = Eigen::EigenSolver<Eigen::Matrix<double, N, N>>(C, false).eigenvalues();
  std::array<std::complex<double>, N> out;
  for (size_t k = 0; k < N; ++k) out[k] = ev[k];
  return sorted(out);
}

// ω_pn, ζ_p, s_p from the position-loop poles: the real root is s = −s_p, the other two are
// −ζ_p·ω_pn ± j·ω_pn·√(1 − ζ_p²) (23). With three real roots the one nearest the origin is taken as −s_p.
void position_factors(AxisDesign& d) {
  const auto& p = d.poles_position;
  int real = 0;
  for (int k = 0; k < 3; ++k)
    if (std::fabs(p[k].imag()) < std::fabs(p[real].imag()) ||
        (std::fabs(p[k].imag()) == std::fabs(p[real].imag()) && p[k].real() > p[real].real()))
      real = k;
  d.s_p = -p[real].real();
  std::complex<double> a = p[(real + 1) % 3], b = p[(real + 2) % 3];
  d.omega_pn = std::sqrt(std::abs(a * b));
  d.zeta_p = -(a + b).real() / (2 * d.omega_pn);
}

}  // namespace

std::array<std::complex<double>, 2> speed_loop_poles(double omega_n, double zeta) {
  return roots<2>({omega_n * omega_n, 2 * zeta * omega_n});
}

std::array<std::complex<double>, 3> position_loop_poles(double omega_n, double zeta, double K_PP,
                                                        double K_I) {
  const double a0 = K_PP * omega_n * omega_n, a1 = omega_n * omega_n * (1 + K_PP / K_I),
               a2 = 2 * zeta * omega_n;
  return roots<3>({a0, a1, a2});  // (22)
}

Expected<AxisDesign> design_axis(const AxisPlant& plant, const DesignChoice& c) {
  if (auto bad = check_plant(plant); !bad) return Error{bad.error()};
  if (!(c.zeta > 0 && c.zeta <= 1)) return Error{text("zeta must lie in (0, 1], got %g", c.zeta)};
  if (!(c.n_T > 0.5) || !std::isfinite(c.n_T))
    return Error{text("n_T must be > 0.5 (else K_P = (2·n_T − 1)/g ≤ 0), got %g", c.n_T)};
  AxisDesign d;
  d.g = 1 / plant.D;        // (4)
  d.T = plant.J / plant.D;  // (4)
  d.zeta = c.zeta;
  d.omega_n = c.n_T / (c.zeta * d.T);                                       // (12)
  d.gains.K_P = (2 * c.n_T - 1) / d.g;                                      // (13)
  d.gains.K_I = c.n_T * c.n_T / (c.zeta * c.zeta * d.T * (2 * c.n_T - 1));  // (14)
  const double K_I = d.gains.K_I;
  if (!(c.s_p > 0 && c.s_p < K_I))
    return Error{text("s_p must lie in (0, K_I) = (0, %.6g) 1/s, got %g", K_I, c.s_p)};
  const double x = c.s_p / d.omega_n, quad = 1 - 2 * c.zeta * x + x * x;
  d.gains.K_PP = K_I * c.s_p * quad / (K_I - c.s_p);               // (32)
  d.omega_pn = d.omega_n * std::sqrt(K_I * quad / (K_I - c.s_p));  // (34)
  d.zeta_p = (2 * c.zeta * d.omega_n - c.s_p) / (2 * d.omega_pn);  // (35)
  d.s_p = c.s_p;
  d.poles_speed = speed_loop_poles(d.omega_n, d.zeta);
  d.poles_position = position_loop_poles(d.omega_n, d.zeta, d.gains.K_PP, K_I);
  return d;
}

Expected<AxisDesign> analyse_gains(const AxisPlant& plant, const CascadeGains& k) {
  if (auto bad = check_plant(plant); !bad) return Error{bad.error()};
  if (!(k.K_P > 0) || !(k.K_I > 0) || !(k.K_PP > 0) || !std::isfinite(k.K_P + k.K_I + k.K_PP))
    return Error{"gains K_PP, K_P, K_I must be finite and > 0"};
  AxisDesign d;
  d.g = 1 / plant.D;
  d.T = plant.J / plant.D;
  d.gains = k;
  d.omega_n = std::sqrt(k.K_P * k.K_I * d.g / d.T);    // (11)
  d.zeta = (1 + k.K_P * d.g) / (d.T * 2 * d.omega_n);  // (10)
  d.poles_speed = speed_loop_poles(d.omega_n, d.zeta);
  d.poles_position = position_loop_poles(d.omega_n, d.zeta, k.K_PP, k.K_I);
  position_factors(d);
  return d;
}

AxisPlant axis_plant(const RobotModel& model, int axis, bool with_link, const VecX& q_ref) {
  const DriveParams& drive = model.drives[axis];
  AxisPlant p;
  p.i = drive.gear_ratio;
  p.D = drive.viscous_friction;
  p.J = drive.motor_inertia;
  if (with_link) {
    DynamicsData data(model);
    DynamicsOptions rigid;
    rigid.armature = false;
    p.J += crba(model, data, q_ref, rigid)(axis, axis) / (p.i * p.i);
  }
  return p;
}

Expected<ModelAxisDesign> model_axis_design(const RobotModel& model, int k, const AxisPlant& plant,
                                            const DesignOverride& o) {
  const AxisControl& c = model.control[k];
  const std::string where = "axis " + model.joint_names[k] + ": ";
  if (c.has_gains && !o.any()) {  // explicit gains in the file win over its design choices
    auto d = analyse_gains(plant, {c.K_PP, c.K_P, c.K_I});
    if (!d) return Error{where + d.error()};
    return ModelAxisDesign{*d, "gains from the model file"};
  }
  DesignChoice choice;
  choice.zeta = !std::isnan(o.zeta) ? o.zeta : c.zeta.value_or(0.5);
  choice.n_T = !std::isnan(o.n_T) ? o.n_T : c.n_T.value_or(NAN);
  choice.s_p = !std::isnan(o.s_p) ? o.s_p : c.s_p.value_or(NAN);
  const std::string pointer = "/joints/" + std::to_string(k) + "/control/";
  if (std::isnan(choice.n_T)) return Error{where + "no n_T: give " + pointer + "n_T in the model (or --nT)"};
  if (std::isnan(choice.s_p))
    return Error{where + "no s_p: give " + pointer + "s_p_per_s in the model (or --sp)"};
  auto d = design_axis(plant, choice);
  if (!d) return Error{where + d.error()};
  return ModelAxisDesign{*d, o.any() ? "design (overridden)" : "design (model file)"};
}

Expected<std::vector<CascadeGains>> model_gains(const RobotModel& model) {
  std::vector<CascadeGains> gains;
  for (int k = 0; k < model.nq; ++k) {
    const AxisPlant plant = axis_plant(model, k, true, model.home);
    auto d = model_axis_design(model, k, plant);
    // Located like the loader's errors: a plant the design cannot use is the drive's data, the rest the
    // axis's control data.
    const std::string at = "/joints/" + std::to_string(k) + (check_plant(plant) ? "/control" : "/drive");
    if (!d) return Error{at + ": " + d.error()};
    gains.push_back(d->design.gains);
  }
  return gains;
}

}  // namespace rds
