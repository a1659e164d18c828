#pragma once
// The random programs of tests/rcs/lookahead_random_test.cpp (issue #13): the generator of seeded
// rds-program/1 JSON programs (LIN/CIRC/PTP/WAIT with random targets, speeds, planners, fly-by and look-ahead
// depths), the programmed paths the checks measure against, and the statistics each TEST prints. Included by
// that test only.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "sim/core/pose.hpp"
#include "sim/kinematics/forward_kinematics.hpp"
#include "sim/kinematics/inverse_kinematics.hpp"
#include "sim/model/robot_model.hpp"

namespace rds::test::random_chains {

using Json = nlohmann::json;

inline int env_int(const char* name, int fallback) {
  const char* v = std::getenv(name);
  if (!v || !*v) return fallback;
  char* end = nullptr;
  const long n = std::strtol(v, &end, 10);
  return end && *end == 0 && n >= 0 ? static_cast<int>(n) : fallback;
}

inline std::string num(double x, int digits = 4) {
  std::ostringstream s;
  s.precision(digits);
  s << x;
  return s.str();
}
inline std::string vec(const Vec3& x, int digits = 4) {
  std::ostringstream s;
  s.precision(digits);
  s << "(" << x[0] << ", " << x[1] << ", " << x[2] << ")";
  return s.str();
}

// ----------------------------------------------------------------------------------------------------------
// The programmed path of a LIN (segment) or CIRC (arc from p0 through via to p1), for "is this sample on
// its motion's path" and "how much path is left / done".
struct Path {
  bool arc = false;
  Vec3 p0 = Vec3::Zero(), p1 = Vec3::Zero(), c = Vec3::Zero(), n = Vec3::UnitZ();
  double R = 0, phi = 0, length = 0;

  static Path line(const Vec3& p0, const Vec3& p1) {
    Path p;
    p.p0 = p0, p.p1 = p1, p.length = (p1 - p0).norm();
    return p;
  }
  static Path circle(const Vec3& p0, const Vec3& via, const Vec3& p1) {
    Path p;
    p.arc = true, p.p0 = p0, p.p1 = p1;
    const Vec3 ab = via - p0, ac = p1 - p0, nn = ab.cross(ac);
    p.c = p0 + (ab.squaredNorm() * ac.cross(nn) + ac.squaredNorm() * nn.cross(ab)) / (2 * nn.squaredNorm());
    p.n = nn.normalized();
    p.R = (p0 - p.c).norm();
    if (p.angle(via) > p.angle(p1)) p.n = -p.n;  // the sense that passes via
    p.phi = p.angle(p1);
    p.length = p.R * p.phi;
    return p;
  }
  // Angle about n from p0's radius to x's, in [0, 2π).
  double angle(const Vec3& x) const {
    const Vec3 u0 = (p0 - c).normalized(), e = x - c, r = e - e.dot(n) * n;
    double a = std::atan2(u0.cross(r).dot(n), u0.dot(r));
    if (a < 0) a += 2 * kPi;
    return a;
  }
  double distance(const Vec3& x) const {
    if (!arc) {
      const Vec3 d = p1 - p0;
      const double s = length > 0 ? std::clamp((x - p0).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
      return (x - p0 - s * d).norm();
    }
    const Vec3 e = x - c;
    const double h = e.dot(n), r = (e - h * n).norm();
    if (angle(x) <= phi + 1e-12) return std::hypot(h, r - R);
    return std::min((x - p0).norm(), (x - p1).norm());
  }
  // Path length from p0 to the point of the path nearest x.
  double done(const Vec3& x) const {
    if (!arc) return length > 0 ? std::clamp((x - p0).dot(p1 - p0) / length, 0.0, length) : 0.0;
    const double a = angle(x);
    if (a <= phi) return R * a;
    return (x - p0).norm() < (x - p1).norm() ? 0.0 : length;
  }
  Vec3 end_tangent() const {
    if (!arc) return (p1 - p0).normalized();
    return n.cross(p1 - c).normalized();
  }
};

// ----------------------------------------------------------------------------------------------------------
// Worst margins over all cases: the largest value/limit seen per check, and where.
struct Worst {
  double ratio = -1e300;
  std::string where;
};

struct Stats {
  int cases = 0, plans = 0, refused_cases = 0, failing_cases = 0, printed = 0;
  int known_cases = 0;  // failing only checks of kKnownDefects
  long samples = 0, exact_stops = 0, chain_samples = 0;
  std::map<std::string, int> refusals, motions, flybys, messages, failures;
  std::map<std::string, double> totals;               // summed figures (cycle times), printed
  std::map<std::string, Worst> worst, worst_passing;  // over all cases / over the cases that pass
  double seconds = 0, plan_seconds = 0;

  void see(const std::string& check, double ratio, const std::function<std::string()>& where) {
    Worst& w = worst[check];
    if (ratio > w.ratio) w = {ratio, where()};
  }
  // Adds one case's figures (its `worst` also to worst_passing when it passed).
  void merge(const Stats& c, bool passing) {
    plans += c.plans;
    samples += c.samples, exact_stops += c.exact_stops, chain_samples += c.chain_samples;
    plan_seconds += c.plan_seconds;
    auto add = [](std::map<std::string, int>& to, const std::map<std::string, int>& from) {
      for (const auto& [k, n] : from) to[k] += n;
    };
    add(refusals, c.refusals), add(motions, c.motions), add(flybys, c.flybys), add(messages, c.messages);
    for (const auto& [k, x] : c.totals) totals[k] += x;
    for (const auto& [k, w] : c.worst) {
      if (w.ratio > worst[k].ratio) worst[k] = w;
      if (passing && w.ratio > worst_passing[k].ratio) worst_passing[k] = w;
    }
  }
  std::string summary() const {
    std::ostringstream s;
    s << cases << " cases, " << plans << " plans (" << num(1e3 * seconds / std::max(1, cases), 3)
      << " ms per case, " << num(1e3 * plan_seconds / std::max(1, cases), 3) << " of them planning), "
      << samples << " samples (" << chain_samples << " in Cartesian look-ahead chains), " << exact_stops
      << " exact stops; " << refused_cases << " cases still refused after retries\n";
    auto list = [&](const char* what, const std::map<std::string, int>& m) {
      s << "  " << what << ":";
      for (const auto& [k, n] : m) s << " " << k << " " << n << ",";
      s << "\n";
    };
    list("motions", motions);
    list("fly-bys done", flybys);
    list("messages", messages);
    list("refusals (retried)", refusals);
    if (!failures.empty()) list("FAILURES by check", failures);
    for (const auto& [k, x] : totals) s << "  " << k << ": " << num(x, 6) << "\n";
    for (const auto* m : {&worst, &worst_passing}) {
      s << "  worst value/limit per check, over " << (m == &worst ? "all cases" : "the cases that pass")
        << ":\n";
      for (const auto& [k, w] : *m) s << "    " << k << ": " << num(w.ratio, 6) << "  (" << w.where << ")\n";
    }
    return s.str();
  }
};

// The largest value/limit of one check within a case and the sample it is at, reported to Stats once per
// case (the checks run at every sample of every axis; Stats::see builds strings).
struct Peak {
  double ratio = -1e301;
  size_t k = 0;
  int axis = -1;
  void see(double r, size_t at, int ax = -1) {
    if (r > ratio) ratio = r, k = at, axis = ax;
  }
};

// ----------------------------------------------------------------------------------------------------------
// The random program generator. Targets lie in a box in front of the Puma where it has room (its centre
// 0.15 m nearer the base and 0.05 m lower than the fixture's X0; measured: 200 of 200 random LINs inside it
// plan), orientations within ±12° (A, B, C) of X0's. A target is redrawn when the IK cannot reach it or
// its path in the current configuration (8 probes) — except for 15 % of the paths (only the target) and a
// few LINs far out of the box (not even the target), which the planner may refuse: the test retries those.
// LINs also continue the path at a gentle angle, turn sharply, go straight back or are short; a CIRC is
// tangent to the path it continues (R 20–150 mm) or runs through random points.
// SmoothPtp: smooth PTPs only, C_PTP on most — the joint-space look-ahead chain: random targets in the box,
// continuations along the joint direction arriving (collinear in joint space), reversals, short steps.
enum class Family { SmoothLinCirc, Mixed, SmoothPtp };

class Generator {
 public:
  Generator(const RobotModel& m, const InverseKinematics& ik, const VecX& q0, const Iso3& X0, Family family,
            uint32_t seed)
      : m_(m), ik_(ik), q0_(q0), abc0_(abc_deg_from_pose(X0)), family_(family), rng_(seed) {
    centre_ = X0.translation() + Vec3(-0.15, 0, -0.05);
  }

  // A program: a PTP to a random start in the box, then 3–8 motions, the last without fly-by.
  Json program(int case_index) {
    Json p;
    p["format"] = "rds-program/1";
    p["name"] = "random chain case " + std::to_string(case_index);
    p["start"]["joints_deg"] = {10, 50, -135, 15, 40, -15};  // the fixture's q0
    p["settings"]["ipo_cycle_s"] = uniform() < 0.1 ? 0.004 : 0.012;
    const bool mixed = family_ == Family::Mixed;
    p["settings"]["lookahead_depth"] = uniform() < 0.5 ? 3 : mixed ? pick(0, 5) : pick(1, 5);
    ramp_program_ = mixed && uniform() < 0.1;
    const int n = pick(3, 8);
    states_.assign(1, State{q0_, tcp_in_world(m_, q0_), Vec3::Zero()});
    motions_.clear();
    for (int k = 0; k <= n; ++k) draw(k, n);
    p["motions"] = motions_;
    return p;
  }
  // Draws motion k (0-based) and everything after it again (the planner refused it).
  Json redraw(Json p, int k) {
    const int n = static_cast<int>(p["motions"].size()) - 1;
    states_.resize(k + 1);
    while (static_cast<int>(motions_.size()) > k) motions_.erase(motions_.size() - 1);
    for (int j = k; j <= n; ++j) draw(j, n);
    p["motions"] = motions_;
    return p;
  }

 private:
  struct State {
    VecX q;    // joints at the motion's start (as the IK resolves its end)
    Iso3 X;    // TCP there
    Vec3 dir;  // the direction the path arrives with (0: at rest from a PTP / the start)
    VecX dq;   // the joint step of the PTP arriving (empty: none)
  };
  double uniform(double lo = 0, double hi = 1) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }
  int pick(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  Vec3 in_box() { return centre_ + Vec3(uniform(-0.12, 0.12), uniform(-0.25, 0.25), uniform(-0.12, 0.12)); }
  bool inside(const Vec3& x) const {
    const Vec3 e = (x - centre_).cwiseAbs();
    return e.x() <= 0.13 && e.y() <= 0.26 && e.z() <= 0.13;
  }
  Vec3 random_unit() {
    Vec3 v;
    do v = Vec3(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
    while (v.norm() < 0.1 || v.norm() > 1);
    return v.normalized();
  }
  // d turned by `angle` about a random axis perpendicular to it.
  Vec3 turned(const Vec3& d, double angle) {
    const Vec3 axis = d.cross(random_unit()).normalized();
    return Eigen::AngleAxisd(angle, axis) * d;
  }
  Vec3 orientation(const State& s) {
    const double r = uniform();
    if (r < 0.5) return abc_deg_from_pose(s.X);
    if (r < 0.65) return abc_deg_from_pose(s.X) + Vec3(uniform(-3, 3), uniform(-3, 3), uniform(-3, 3));
    return abc0_ + Vec3(uniform(-12, 12), uniform(-12, 12), uniform(-12, 12));
  }
  static Json xyz(const Vec3& x) { return {x[0], x[1], x[2]}; }
  // IK in the configuration of q (a LIN/CIRC keeps its Status), nearest to q.
  std::optional<VecX> solve(const Iso3& X, const VecX& seed, bool keep_status) const {
    IkRequest req;
    req.X_WT = X;
    req.seed = seed;
    if (keep_status) req.status = ik_.status_bits(seed);
    const IkResult r = ik_.solve(req);
    if (r.solutions.empty()) return std::nullopt;
    return r.solutions.front().q;
  }
  // The path from s to X (a function of the fraction), probed at 8 points in s's configuration.
  std::optional<VecX> probe(const State& s, const std::function<Vec3(double)>& at, const Iso3& X) {
    if (uniform() < 0.15) return solve(X, s.q, true);  // the target only: the planner may refuse the path
    VecX q = s.q;
    const Quat r0(s.X.linear()), r1(X.linear());
    for (int i = 1; i <= 8; ++i) {
      Iso3 Xi = Iso3::Identity();
      Xi.translation() = at(i / 8.0);
      Xi.linear() = r0.slerp(i / 8.0, r1).toRotationMatrix();
      const auto qi = solve(i == 8 ? X : Xi, q, true);
      if (!qi || (*qi - q).cwiseAbs().maxCoeff() > 0.6) return std::nullopt;
      q = *qi;
    }
    return q;
  }

  void speeds(Json& j, bool cartesian) {
    const bool ramp = ramp_program_ || (family_ == Family::Mixed && uniform() < 0.2);
    j["planner"] = ramp ? "ramp" : "smooth";
    if (cartesian) {
      j["vel_cp"] = uniform(0.05, 0.5);
      j["acc_cp"] = uniform(1, 3);
      j["jerk_cp"] = uniform(10, 30);
      if (family_ == Family::Mixed && uniform() < 0.08) j["ori"] = "joint";
    } else {
      j["vel_axis_pct"] = pick(20, 100);
      j["acc_axis_pct"] = pick(20, 100);
      if (uniform() < 0.2) j["jerk_axis_pct"] = pick(20, 100);
    }
  }
  void approx(Json& j, const std::string& type, bool last) {
    if (last) return;
    const double r = uniform();
    if (type == "PTP") {
      if (r < (family_ == Family::SmoothPtp ? 0.85 : 0.6)) j["approx"]["ptp_pct"] = pick(10, 100);
    } else if (family_ == Family::SmoothLinCirc) {
      if (r < 0.85) j["approx"]["dis_m"] = uniform(0.002, 0.03);
    } else if (r < 0.45) {
      j["approx"]["dis_m"] = uniform(0.002, 0.03);
    } else if (r < 0.5) {
      j["approx"]["dis_m"] = uniform(0.03, 0.1);
    } else if (r < 0.65) {
      j["approx"]["vel_pct"] = pick(10, 100);
    } else if (r < 0.75) {
      j["approx"]["ori_deg"] = uniform(1, 20);
    }
  }

  void draw(int k, int n) {
    const State s = states_[k];
    const bool last = k == n, mixed = family_ == Family::Mixed;
    std::string type = "PTP";
    if (k > 0 && family_ != Family::SmoothPtp) {
      const double r = uniform();
      if (!mixed)
        type = r < 0.65 ? "LIN" : "CIRC";
      else
        type = r < 0.4 ? "LIN" : r < 0.62 ? "CIRC" : r < 0.95 ? "PTP" : "WAIT";
    }
    Json j;
    j["type"] = type;
    if (type == "WAIT") {
      j["s"] = uniform(0, 0.1);
      motions_.push_back(j);
      states_.push_back({s.q, s.X, Vec3::Zero()});
      return;
    }
    for (int attempt = 0;; ++attempt) {
      if (attempt == 50) {  // nothing reachable from here: a short PTP home (always plans)
        type = "PTP";
        j = Json{{"type", "PTP"}, {"joints_deg", {10, 50, -135, 15, 40, -15}}};
        speeds(j, false);
        motions_.push_back(j);
        states_.push_back({q0_, tcp_in_world(m_, q0_), Vec3::Zero()});
        return;
      }
      if (type == "PTP" && family_ == Family::SmoothPtp && k > 0 && s.dq.size() && uniform() < 0.35) {
        // Along the joint direction arriving (λ > 0: straight on, the look-ahead keeps the speed; λ < 0:
        // back), within the joint limits.
        const double r = uniform();
        const double lambda = r < 0.6 ? uniform(0.2, 1.5) : r < 0.8 ? uniform(-1, -0.2) : uniform(0.02, 0.1);
        const VecX q1 = s.q + lambda * s.dq;
        bool within = true;
        for (int i = 0; i < m_.nq; ++i)
          within = within && q1[i] > m_.limits[i].q_min + 1e-3 && q1[i] < m_.limits[i].q_max - 1e-3;
        if (!within) continue;
        Json q = Json::array();
        for (int i = 0; i < m_.nq; ++i) q.push_back(q1[i] * kRadToDeg);
        j["joints_deg"] = q;
        speeds(j, false);
        approx(j, type, last);
        motions_.push_back(j);
        states_.push_back({q1, tcp_in_world(m_, q1), Vec3::Zero(), q1 - s.q});
        return;
      }
      if (type == "PTP") {
        const Iso3 X = pose_from_xyz_abc_deg(
            in_box(), abc0_ + Vec3(uniform(-12, 12), uniform(-12, 12), uniform(-12, 12)));
        IkRequest req;
        req.X_WT = X;
        req.seed = s.q;
        const IkResult r = ik_.solve(req);
        if (r.solutions.empty()) continue;
        const bool other = k > 0 && uniform() < 0.15;  // sometimes another configuration
        const IkSolution& sol = r.solutions[other ? pick(0, static_cast<int>(r.solutions.size()) - 1) : 0];
        if (uniform() < 0.7 || !sol.status) {
          Json q = Json::array();
          for (int i = 0; i < m_.nq; ++i) q.push_back(sol.q[i] * kRadToDeg);
          j["joints_deg"] = q;
        } else {
          j["pose"] = {{"xyz_m", xyz(X.translation())},
                       {"abc_deg", xyz(abc_deg_from_pose(X))},
                       {"status", *sol.status},
                       {"turn", sol.turn}};
        }
        speeds(j, false);
        if (k > 0 || family_ != Family::SmoothLinCirc) approx(j, type, last);
        motions_.push_back(j);
        states_.push_back({sol.q, tcp_in_world(m_, sol.q), Vec3::Zero(), sol.q - s.q});
        return;
      }
      const Vec3 p0 = s.X.translation();
      const Vec3 abc = orientation(s);
      if (type == "LIN") {
        Vec3 p1;
        const double r = uniform();
        if (r < 0.15 && s.dir.norm() > 0)
          p1 = p0 + uniform(0.02, 0.25) * turned(s.dir, uniform(0, 30) * kDegToRad);  // gentle corner
        else if (r < 0.23 && s.dir.norm() > 0)
          p1 = p0 + uniform(0.03, 0.2) * turned(s.dir, uniform(60, 180) * kDegToRad);  // sharp corner
        else if (r < 0.26 && s.dir.norm() > 0)
          p1 = p0 - uniform(0.01, 0.2) * s.dir;  // straight back (the look-ahead stops: the path reverses)
        else if (r < 0.35)
          p1 = p0 + uniform(0.002, 0.03) * random_unit();  // short
        else if (r < 0.4)
          p1 = centre_ + Vec3(uniform(-0.3, 0.3), uniform(-0.45, 0.45), uniform(-0.3, 0.3));  // far: refusals
        else
          p1 = in_box();
        if ((r >= 0.35 && r < 0.4 ? p1.norm() > 1.0 : !inside(p1)) || (p1 - p0).norm() < 1e-3) continue;
        const Iso3 X = pose_from_xyz_abc_deg(p1, abc);
        const bool unchecked = r >= 0.35 && r < 0.37;  // not even the target: the planner refuses (201)
        const auto q = unchecked ? std::optional<VecX>(solve(X, s.q, true).value_or(s.q))
                                 : probe(
                                       s, [&](double f) -> Vec3 { return p0 + f * (p1 - p0); }, X);
        if (!q) continue;
        j["pose"] = {{"xyz_m", xyz(p1)}, {"abc_deg", xyz(abc)}};
        speeds(j, true);
        approx(j, type, last);
        motions_.push_back(j);
        states_.push_back({*q, X, (p1 - p0).normalized()});
        return;
      }
      // CIRC: tangent to the arriving path (R 20–150 mm, 30–180°) or through random points.
      Vec3 via, p1;
      if (s.dir.norm() > 0 && uniform() < 0.3) {
        const double R = uniform(0.02, 0.15), th = uniform(30, 180) * kDegToRad;
        const Vec3 u = s.dir.cross(random_unit()).normalized();  // towards the centre
        const Vec3 c = p0 + R * u, axis = s.dir.cross(u);        // turns s.dir towards u
        p1 = c + Eigen::AngleAxisd(th, axis) * (p0 - c);
        via = c + Eigen::AngleAxisd(th / 2, axis) * (p0 - c);
      } else {
        p1 = in_box();
        const Vec3 chord = p1 - p0;
        if (chord.norm() < 0.02) continue;
        const Vec3 u = chord.cross(random_unit()).normalized();
        via = 0.5 * (p0 + p1) + u * (0.5 * chord.norm() * uniform(0.1, 1.5));
      }
      if (!inside(p1) || !inside(via)) continue;
      const Path path = Path::circle(p0, via, p1);
      if (!std::isfinite(path.R) || path.R > 1.0) continue;
      const Iso3 X = pose_from_xyz_abc_deg(p1, abc);
      const auto q = probe(
          s,
          [&](double f) -> Vec3 { return path.c + Eigen::AngleAxisd(f * path.phi, path.n) * (p0 - path.c); },
          X);
      if (!q) continue;
      j["via"] = {{"xyz_m", xyz(via)}};
      j["pose"] = {{"xyz_m", xyz(p1)}, {"abc_deg", xyz(abc)}};
      speeds(j, true);
      approx(j, type, last);
      motions_.push_back(j);
      states_.push_back({*q, X, path.end_tangent()});
      return;
    }
  }

  const RobotModel& m_;
  const InverseKinematics& ik_;
  VecX q0_;
  Vec3 abc0_, centre_;
  Family family_;
  std::mt19937 rng_;
  bool ramp_program_ = false;
  std::vector<State> states_;
  Json motions_ = Json::array();
};

// One line per motion: what a reader needs to see the program's shape.
inline std::string describe(const Json& p) {
  std::ostringstream s;
  s << "  settings " << p["settings"].dump() << "\n";
  int i = 1;
  for (const Json& mj : p["motions"]) {
    s << "  " << i++ << " " << mj["type"].get<std::string>();
    if (mj.contains("joints_deg")) {
      s << " joints_deg [";
      for (const Json& x : mj["joints_deg"]) s << num(x.get<double>()) << " ";
      s << "]";
    }
    if (mj.contains("via"))
      s << " via " << vec(Vec3(mj["via"]["xyz_m"][0], mj["via"]["xyz_m"][1], mj["via"]["xyz_m"][2]));
    if (mj.contains("pose")) {
      const Json& x = mj["pose"];
      s << " to " << vec(Vec3(x["xyz_m"][0], x["xyz_m"][1], x["xyz_m"][2])) << " abc "
        << vec(Vec3(x["abc_deg"][0], x["abc_deg"][1], x["abc_deg"][2]), 3);
      if (x.contains("status")) s << " status " << x["status"] << " turn " << x["turn"];
    }
    for (const char* k : {"s", "planner", "vel_cp", "acc_cp", "jerk_cp", "vel_axis_pct", "acc_axis_pct",
                          "jerk_axis_pct", "ori"})
      if (mj.contains(k))
        s << " " << k << " " << (mj[k].is_number() ? num(mj[k].get<double>(), 3) : mj[k].dump());
    if (mj.contains("approx")) s << " approx " << mj["approx"].dump();
    s << "\n";
  }
  return s.str();
}

}  // namespace rds::test::random_chains
