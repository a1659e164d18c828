// rds design: the paper's control design (section 4.1) for every axis, or one, from the model's machine data.
#include <cmath>
#include <memory>

#include "client_cpp/cli/cli_util.hpp"
#include "client_cpp/cli/commands.hpp"
#include "sim/control/design.hpp"
#include "sim/model/validate_model.hpp"
#include "sim/rcs/messages.hpp"

namespace rds::cli {
namespace {

struct Args {
  std::string model, inertia = "home";
  int axis = 0;  // 1-based; 0 = all
  double zeta = NAN, n_T = NAN, s_p = NAN;
};

nlohmann::json poles_json(const auto& poles) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& p : poles) out.push_back({p.real(), p.imag()});
  return out;
}

nlohmann::json design_json(int axis, const AxisPlant& plant, const AxisDesign& d, const std::string& source) {
  return {{"axis", axis},
          {"source", source},
          {"J_kgm2", plant.J},
          {"D_Nms_per_rad", plant.D},
          {"i", plant.i},
          {"g", d.g},
          {"T", d.T},
          {"omega_n", d.omega_n},
          {"zeta", d.zeta},
          {"K_P", d.gains.K_P},
          {"K_I", d.gains.K_I},
          {"K_PP", d.gains.K_PP},
          {"omega_pn", d.omega_pn},
          {"zeta_p", d.zeta_p},
          {"s_p", d.s_p},
          {"poles_speed", poles_json(d.poles_speed)},
          {"poles_position", poles_json(d.poles_position)}};
}

void run_design(const Args& a) {
  const RobotModelPtr m = load_model_or_throw(a.model);
  if (a.axis < 0 || a.axis > m->nq)
    throw UsageError("--axis: must be 1.." + std::to_string(m->nq) + ", got " + std::to_string(a.axis));
  // Given values in the model file's ranges (validate_model), named by their flag.
  if (!std::isnan(a.zeta) && !(a.zeta >= MachineBounds::zeta_min && a.zeta <= 1))
    throw UsageError(format_text("--zeta: must be in [%g, 1], got %g", MachineBounds::zeta_min, a.zeta));
  for (const auto& [flag, v, lo, hi] : {std::tuple{"--nT", a.n_T, 0.5, MachineBounds::n_T},
                                        std::tuple{"--sp", a.s_p, 0.0, MachineBounds::s_p}})
    if (!std::isnan(v) && !(v > lo && v <= hi))
      throw UsageError(std::string(flag) + format_text(": must be in (%g, %g], got %g", lo, hi, v));
  const DesignOverride choice{a.zeta, a.n_T, a.s_p};
  nlohmann::json axes = nlohmann::json::array();
  for (int k = 0; k < m->nq; ++k) {
    if (a.axis != 0 && k != a.axis - 1) continue;
    const AxisPlant plant = axis_plant(*m, k, a.inertia == "home", m->home);
    auto d = model_axis_design(*m, k, plant, choice);
    if (!d) throw UsageError(d.error());
    axes.push_back(
        design_json(k + 1, plant, d->design,
                    d->source == "design (overridden)" ? std::string("design (command line)") : d->source));
  }
  print_json({{"axes", axes},
              {"inertia", a.inertia == "home" ? "J = J_m + H_kk(home)/i² (motor side, link at home)"
                                              : "J = J_m (motor only)"}});
}

}  // namespace

void add_design_command(CLI::App& app) {
  auto a = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("design", "cascade-control design of the paper's section 4.1, per axis");
  sub->add_option("--model", a->model, "robot model file")->required();
  sub->add_option("--axis", a->axis, "one axis, 1..n (default: all)");
  sub->add_option("--zeta", a->zeta, "speed-loop damping ζ in [0.01, 1] (default: model file, else 0.5)");
  sub->add_option("--nT", a->n_T, "pole-distance factor n_T > 0.5, eq. (12)");
  sub->add_option("--sp", a->s_p, "real position-loop pole s_p in (0, K_I) [1/s]");
  sub->add_option("--inertia", a->inertia, "home (motor + link at home, default) or motor")
      ->check(CLI::IsMember({"home", "motor"}));
  sub->callback([a] { run_design(*a); });
}

}  // namespace rds::cli
