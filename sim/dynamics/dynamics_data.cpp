#include "sim/dynamics/dynamics_data.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "sim/kinematics/forward_kinematics.hpp"

namespace rds {

DynamicsData::DynamicsData(const RobotModel& model)
    : S(model.nq),
      I(model.nq),
      gravity_base(model.base.linear().transpose() * model.gravity),
      armature(model.armature()),
      X(model.nq),
      v(model.nq),
      a(model.nq),
      f(model.nq),
      c(model.nq),
      U(model.nq),
      pA(model.nq),
      IA(model.nq),
      D(model.nq),
      u(model.nq),
      tau_net(model.nq),
      tau(model.nq),
      qdd(model.nq),
      M(model.nq, model.nq),
      Ic(model.nq) {
  for (int i = 0; i < model.nq; ++i) {
    const LinkInertial& L = model.links[i];
    I[i] = spatial_inertia(L.mass, L.com, L.inertia);
    // Joint i's axis is fixed in link frame i: modified DH has it as z_i through the origin; standard DH as
    // z_{i−1}, whose direction and a point (origin of frame i−1) read the same in frame i at any q.
    if (model.convention == DhConvention::Modified) {
      S[i] << 0, 0, 1, 0, 0, 0;
    } else {
      const Iso3 X_prev_i = dh_transform(model.convention, model.dh[i], 0.0);
      const Vec3 u_axis = X_prev_i.linear().transpose() * Vec3::UnitZ();
      const Vec3 r_point = -(X_prev_i.linear().transpose() * X_prev_i.translation());
      S[i].head<3>() = u_axis;
      S[i].tail<3>() = r_point.cross(u_axis);
    }
  }
}

std::optional<std::string> validate_payload(const Payload& p) {
  // 0 (none) or a real load: lighter than a gram is no payload, and such values break ODE's mass checks.
  if (!std::isfinite(p.mass) || p.mass < 0 || (p.mass > 0 && p.mass < 1e-3) || p.mass > 1e4)
    return "payload mass must be 0 or in [0.001, 10000] kg";
  if (!p.com.allFinite() || p.com.norm() > 100)
    return "payload centre of mass must lie within 100 m of the flange";
  if (!p.inertia.allFinite() || p.inertia.cwiseAbs().maxCoeff() > 1e5)
    return "payload inertia entries must be finite and at most 1e5 kg·m²";
  if ((p.inertia - p.inertia.transpose()).cwiseAbs().maxCoeff() >
      1e-12 * (1 + p.inertia.cwiseAbs().maxCoeff()))
    return "payload inertia must be symmetric";
  const Vec3 m = Eigen::SelfAdjointEigenSolver<Mat3>(p.inertia).eigenvalues();
  if (m[0] < -1e-12 * (1 + m[2])) return "payload inertia must be positive semi-definite";
  if (m[0] + m[1] < m[2] * (1 - 1e-9)) return "payload inertia violates the triangle inequality";
  if (p.mass == 0 && m[2] > 0) return "a payload without mass cannot have inertia";
  return std::nullopt;
}

void set_payload(const RobotModel& model, DynamicsData& data, const Payload& payload) {
  const int n = model.nq - 1;
  const LinkInertial& L = model.links[n];
  data.I[n] =
      spatial_inertia(L.mass, L.com, L.inertia) + spatial_inertia(payload.mass, payload.com, payload.inertia);
}

bool is_consistent(const RobotModel& model, const DynamicsData& data) {
  return static_cast<int>(data.S.size()) == model.nq && data.M.rows() == model.nq &&
         data.tau.size() == model.nq;
}

void update_kinematics(const RobotModel& model, DynamicsData& data, const VecX& q) {
  check_joint_vector(model, q, "joint positions");
  for (int i = 0; i < model.nq; ++i)
    data.X[i] = SpatialTransform::from_pose(dh_transform(model.convention, model.dh[i], q[i]));
}

Vec6 gravity_bias(const DynamicsData& data, const DynamicsOptions& options) {
  Vec6 a0 = Vec6::Zero();
  if (options.gravity) a0.tail<3>() = -data.gravity_base;
  return a0;
}

Vec6 flange_wrench_from_tcp(const RobotModel& model, const Vec6& w) {
  const Mat3& R = model.tool.linear();
  Vec6 out;
  out.head<3>() = R * w.head<3>();
  out.tail<3>() = R * w.tail<3>() + model.tool.translation().cross(out.head<3>());
  return out;
}

Vec6 tool_spatial_force(const DynamicsOptions& options) {
  Vec6 f;
  f.head<3>() = options.tool_wrench.tail<3>();
  f.tail<3>() = options.tool_wrench.head<3>();
  return f;
}

}  // namespace rds
