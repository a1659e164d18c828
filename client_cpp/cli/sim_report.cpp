#include "client_cpp/cli/sim_report.hpp"

#include <algorithm>
#include <cmath>

#include "client_cpp/cli/svg_plot.hpp"

namespace rds::cli {

std::string trace_svg(const RobotModel& m, const RunTrace& trace, const std::string& title) {
  PlotSeries top_cmd{"command", {}, {}, "#7f7f7f", true}, top_act{"simulated", {}, {}, plot_color(0)};
  PlotSeries side_cmd = top_cmd, side_act = top_act;
  PlotSeries deviation{"", {}, {}, plot_color(3)};
  std::vector<PlotSeries> error(m.nq), torque(m.nq);
  const std::vector<double> d = trace.path_deviation();
  const std::vector<double>& t = trace.t();
  const std::vector<Vec3>&cmd = trace.tcp_cmd(), &act = trace.tcp_act();
  const std::vector<VecX>&errors = trace.following_error(), &torques = trace.motor_torque();
  for (size_t k = 0; k < t.size(); ++k) {
    top_cmd.x.push_back(cmd[k].x()), top_cmd.y.push_back(cmd[k].y());
    top_act.x.push_back(act[k].x()), top_act.y.push_back(act[k].y());
    side_cmd.x.push_back(cmd[k].x()), side_cmd.y.push_back(cmd[k].z());
    side_act.x.push_back(act[k].x()), side_act.y.push_back(act[k].z());
    deviation.x.push_back(t[k]), deviation.y.push_back(d[k] * 1e3);
    for (int i = 0; i < m.nq; ++i) {
      error[i].x.push_back(t[k]), error[i].y.push_back(errors[k][i] * 1e3);
      torque[i].x.push_back(t[k]), torque[i].y.push_back(torques[k][i] / m.drives[i].motor_torque_max);
    }
  }
  for (int i = 0; i < m.nq; ++i) {
    error[i].label = torque[i].label = m.joint_names[i];
    error[i].color = torque[i].color = plot_color(i);
  }
  const std::vector<PlotPanel> panels = {
      {"TCP path, top view", "x [m]", "y [m]", {top_cmd, top_act}, {}, {}, true},
      {"TCP path, side view", "x [m]", "z [m]", {side_cmd, side_act}, {}, {}, true},
      {"distance of the simulated TCP from the command path", "t [s]", "[mm]", {deviation}, {}, {}, false},
      {"following error q_cmd − q_act", "t [s]", "[mrad]", error, {}, {}, false},
      {"motor torque / its limit", "t [s]", "τ / τ_max", torque, {}, {-1, 1}, false},
  };
  return svg_figure(title, panels);
}

std::string compare_svg(const std::string& title, const RunTrace& a, const std::string& label_a,
                        const RunTrace& b, const std::string& label_b) {
  // The command path of the first run (the second's differs only inside its fly-by zones).
  PlotSeries top_cmd{"command (" + label_a + ")", {}, {}, "#7f7f7f", true}, side_cmd = top_cmd;
  for (const Vec3& p : a.tcp_cmd()) {
    top_cmd.x.push_back(p.x()), top_cmd.y.push_back(p.y());
    side_cmd.x.push_back(p.x()), side_cmd.y.push_back(p.z());
  }
  std::vector<PlotSeries> top = {top_cmd}, side = {side_cmd}, deviation, error;
  int colour = 0;
  for (const auto& [trace, label] : {std::pair{&a, label_a}, std::pair{&b, label_b}}) {
    const char* c = plot_color(colour++);
    PlotSeries t{label, {}, {}, c}, s{label, {}, {}, c}, d{label, {}, {}, c}, e{label, {}, {}, c};
    const std::vector<double> dist = trace->path_deviation();
    const std::vector<Vec3>& act = trace->tcp_act();
    for (size_t k = 0; k < trace->size(); ++k) {
      const double tk = trace->t()[k];
      t.x.push_back(act[k].x()), t.y.push_back(act[k].y());
      s.x.push_back(act[k].x()), s.y.push_back(act[k].z());
      d.x.push_back(tk), d.y.push_back(dist[k] * 1e3);
      e.x.push_back(tk), e.y.push_back(trace->following_error()[k].cwiseAbs().maxCoeff() * 1e3);
    }
    top.push_back(t), side.push_back(s), deviation.push_back(d), error.push_back(e);
  }
  const std::vector<PlotPanel> panels = {
      {"TCP path, top view (simulated)", "x [m]", "y [m]", top, {}, {}, true},
      {"TCP path, side view (simulated)", "x [m]", "z [m]", side, {}, {}, true},
      {"distance of the simulated TCP from the command path", "t [s]", "[mm]", deviation, {}, {}, false},
      {"largest following error over the axes", "t [s]", "[mrad]", error, {}, {}, false},
  };
  return svg_figure(title, panels);
}

}  // namespace rds::cli
