#include "sim/rcs/fine_interpolation.hpp"

#include <algorithm>

namespace rds {

void fine_interpolate(const IpoSample& a, const IpoSample& b, double t, JointCommand& out) {
  const double T = b.t - a.t;
  if (!(T > 0)) {
    out.q = b.q;
    out.qd = b.qd;
    out.qdd = b.qdd;
    return;
  }
  const double s = std::clamp(t - a.t, 0.0, T), T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  for (Eigen::Index i = 0; i < a.q.size(); ++i) {
    // p(s) = c0 + c1 s + … + c5 s⁵ with p, p', p'' given at s = 0 and s = T.
    const double d = b.q[i] - a.q[i], v0 = a.qd[i], v1 = b.qd[i], a0 = a.qdd[i], a1 = b.qdd[i];
    const double c2 = a0 / 2;
    const double c3 = (20 * d - (8 * v1 + 12 * v0) * T - (3 * a0 - a1) * T2) / (2 * T3);
    const double c4 = (-30 * d + (14 * v1 + 16 * v0) * T + (3 * a0 - 2 * a1) * T2) / (2 * T4);
    const double c5 = (12 * d - 6 * (v1 + v0) * T + (a1 - a0) * T2) / (2 * T5);
    out.q[i] = a.q[i] + s * (v0 + s * (c2 + s * (c3 + s * (c4 + s * c5))));
    out.qd[i] = v0 + s * (2 * c2 + s * (3 * c3 + s * (4 * c4 + s * 5 * c5)));
    out.qdd[i] = 2 * c2 + s * (6 * c3 + s * (12 * c4 + s * 20 * c5));
  }
}

}  // namespace rds
