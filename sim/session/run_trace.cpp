#include "sim/session/run_trace.hpp"

#include <algorithm>
#include <cmath>

namespace rds {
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

void RunTrace::add(const StepOutput& o) {
  t_.push_back(o.elapsed_s);
  tcp_cmd_.push_back(o.X_cmd.translation());
  tcp_act_.push_back(o.X_act.translation());
  following_error_.push_back(o.following_error);
  tau_motor_.push_back(o.tau_motor);
  saturated_ |= o.torque_saturated;
  at_limit_ |= o.at_limit;
}

std::vector<double> RunTrace::path_deviation(double window_s) const {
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

double RunTrace::max_tcp_deviation() const {
  double worst = 0;
  for (size_t k = 0; k < t_.size(); ++k) worst = std::max(worst, (tcp_act_[k] - tcp_cmd_[k]).norm());
  return worst;
}

VecX RunTrace::max_following_error() const {
  return column_max(following_error_, nq_);
}
VecX RunTrace::max_motor_torque() const {
  return column_max(tau_motor_, nq_);
}

void csv_header(std::ostream& csv, int n) {
  csv << "t";
  for (const char* name : {"q_cmd", "q_act", "qd_act", "tau_motor"})
    for (int i = 1; i <= n; ++i) csv << "," << name << i;
  csv << ",tcp_cmd_x,tcp_cmd_y,tcp_cmd_z,tcp_act_x,tcp_act_y,tcp_act_z,status,target_id\n";
}

void csv_row(std::ostream& csv, const StepOutput& o) {
  csv << o.elapsed_s;
  for (const VecX* v : {&o.q_cmd, &o.q_act, &o.qd_act, &o.tau_motor})
    for (Eigen::Index i = 0; i < v->size(); ++i) csv << "," << (*v)[i];
  const Vec3 c = o.X_cmd.translation(), a = o.X_act.translation();
  csv << "," << c.x() << "," << c.y() << "," << c.z() << "," << a.x() << "," << a.y() << "," << a.z() << ","
      << to_string(o.status) << "," << o.target_id << "\n";
}

}  // namespace rds
