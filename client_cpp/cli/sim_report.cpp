#include "client_cpp/cli/sim_report.hpp"

#include <algorithm>
#include <cmath>

#include "client_cpp/cli/svg_plot.hpp"

namespace rds::cli {
namespace {

double distance_to_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double u = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + u * ab)).norm();
}

VecX column_max(const std::vector<VecX>& rows, int n) {
  VecX m = VecX::Zero(n);
  for (const VecX& r : rows) m = m.cwiseMax(r.cwiseAbs());
  return m;
}

}  // namespace

void SimTrace::add(const StepOutput& o) {
  t_.push_back(o.elapsed_s);
  tcp_cmd_.push_back(o.X_cmd.translation());
  tcp_act_.push_back(o.X_act.translation());
  following_error_.push_back(o.following_error);
  tau_motor_.push_back(o.tau_motor);
  saturated_ |= o.torque_saturated;
  at_limit_ |= o.at_limit;
}

std::vector<double> SimTrace::path_deviation(double window_s) const {
  const long n = static_cast<long>(t_.size());
  const double dt = n > 1 ? (t_.back() - t_.front()) / static_cast<double>(n - 1) : 1.0;
  const long window = std::max(1L, std::lround(window_s / dt));
  std::vector<double> d(static_cast<size_t>(n));
  for (long j = 0; j < n; ++j) {
    double nearest = (tcp_act_[j] - tcp_cmd_[j]).norm();
    for (long i = std::max(0L, j - window); i < std::min(n - 1, j + window); ++i)
      nearest = std::min(nearest, distance_to_segment(tcp_act_[j], tcp_cmd_[i], tcp_cmd_[i + 1]));
    d[j] = nearest;
  }
  return d;
}

double SimTrace::max_tcp_deviation() const {
  double worst = 0;
  for (size_t k = 0; k < t_.size(); ++k) worst = std::max(worst, (tcp_act_[k] - tcp_cmd_[k]).norm());
  return worst;
}

VecX SimTrace::max_following_error() const {
  return column_max(following_error_, model_.nq);
}
VecX SimTrace::max_motor_torque() const {
  return column_max(tau_motor_, model_.nq);
}

std::string SimTrace::svg(const std::string& title, double window_s) const {
  PlotSeries top_cmd{"command", {}, {}, "#7f7f7f", true}, top_act{"simulated", {}, {}, plot_color(0)};
  PlotSeries side_cmd = top_cmd, side_act = top_act;
  PlotSeries deviation{"", {}, {}, plot_color(3)};
  std::vector<PlotSeries> error(model_.nq), torque(model_.nq);
  const std::vector<double> d = path_deviation(window_s);
  for (size_t k = 0; k < t_.size(); ++k) {
    top_cmd.x.push_back(tcp_cmd_[k].x()), top_cmd.y.push_back(tcp_cmd_[k].y());
    top_act.x.push_back(tcp_act_[k].x()), top_act.y.push_back(tcp_act_[k].y());
    side_cmd.x.push_back(tcp_cmd_[k].x()), side_cmd.y.push_back(tcp_cmd_[k].z());
    side_act.x.push_back(tcp_act_[k].x()), side_act.y.push_back(tcp_act_[k].z());
    deviation.x.push_back(t_[k]), deviation.y.push_back(d[k] * 1e3);
    for (int i = 0; i < model_.nq; ++i) {
      error[i].x.push_back(t_[k]), error[i].y.push_back(following_error_[k][i] * 1e3);
      torque[i].x.push_back(t_[k]),
          torque[i].y.push_back(tau_motor_[k][i] / model_.drives[i].motor_torque_max);
    }
  }
  for (int i = 0; i < model_.nq; ++i) {
    error[i].label = torque[i].label = model_.joint_names[i];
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

std::string SimTrace::svg_compare(const std::string& title, const SimTrace& a, const std::string& label_a,
                                  const SimTrace& b, const std::string& label_b, double window_s) {
  // The command path of the first run (the second's differs only inside its fly-by zones).
  PlotSeries top_cmd{"command (" + label_a + ")", {}, {}, "#7f7f7f", true}, side_cmd = top_cmd;
  for (const Vec3& p : a.tcp_cmd_) {
    top_cmd.x.push_back(p.x()), top_cmd.y.push_back(p.y());
    side_cmd.x.push_back(p.x()), side_cmd.y.push_back(p.z());
  }
  std::vector<PlotSeries> top = {top_cmd}, side = {side_cmd}, deviation, error;
  int colour = 0;
  for (const auto& [trace, label] : {std::pair{&a, label_a}, std::pair{&b, label_b}}) {
    const char* c = plot_color(colour++);
    PlotSeries t{label, {}, {}, c}, s{label, {}, {}, c}, d{label, {}, {}, c}, e{label, {}, {}, c};
    const std::vector<double> dist = trace->path_deviation(window_s);
    for (size_t k = 0; k < trace->t_.size(); ++k) {
      t.x.push_back(trace->tcp_act_[k].x()), t.y.push_back(trace->tcp_act_[k].y());
      s.x.push_back(trace->tcp_act_[k].x()), s.y.push_back(trace->tcp_act_[k].z());
      d.x.push_back(trace->t_[k]), d.y.push_back(dist[k] * 1e3);
      e.x.push_back(trace->t_[k]), e.y.push_back(trace->following_error_[k].cwiseAbs().maxCoeff() * 1e3);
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
