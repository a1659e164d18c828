#include "client_cpp/cli/cli_util.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <vector>

#include "sim/core/pose.hpp"
#include "sim/model/load_model.hpp"

namespace rds::cli {

VecX parse_vector(const std::string& text, const std::string& flag, int expected) {
  std::vector<double> values;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const char* begin = item.c_str();
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(begin, &end);
    while (end && *end == ' ') ++end;
    if (item.empty() || end == begin || *end != '\0')
      throw UsageError(flag + ": \"" + item + "\" is not a number (expected comma-separated numbers)");
    if (!std::isfinite(v) || errno == ERANGE)
      throw UsageError(flag + ": \"" + item + "\" is not a finite number");
    values.push_back(v);
  }
  if (!text.empty() && text.back() == ',') throw UsageError(flag + ": trailing comma");
  if (values.empty()) throw UsageError(flag + ": no values given");
  if (expected > 0 && static_cast<int>(values.size()) != expected)
    throw UsageError(flag + ": expected " + std::to_string(expected) + " values, got " +
                     std::to_string(values.size()));
  return Eigen::Map<VecX>(values.data(), static_cast<Eigen::Index>(values.size()));
}

Vec3 parse_vec3(const std::string& text, const std::string& flag) {
  return parse_vector(text, flag, 3);
}

RobotModelPtr load_model_or_throw(const std::string& path) {
  auto model = load_model_file(path);
  if (!model) throw UsageError(model.error());
  return *model;
}

RobotModelPtr with_gravity(const RobotModelPtr& model, const Vec3& gravity) {
  RobotModel copy = *model;
  copy.gravity = gravity;
  return std::make_shared<const RobotModel>(std::move(copy));
}

VecX joint_vector(const RobotModel& model, const std::string& q_text, const std::string& pose_name,
                  const std::string& flag) {
  if (!q_text.empty() && !pose_name.empty()) throw UsageError("give either " + flag + " or --pose, not both");
  if (!pose_name.empty()) {
    auto it = model.poses.find(pose_name);
    if (it == model.poses.end()) {
      std::string names;
      for (const auto& [name, q] : model.poses) names += (names.empty() ? "" : ", ") + name;
      throw UsageError("--pose: model " + model.name + " has no pose \"" + pose_name +
                       "\" (it has: " + names + ")");
    }
    return it->second;
  }
  if (q_text.empty()) throw UsageError(flag + " is required (or --pose NAME)");
  return parse_vector(q_text, flag, model.nq);
}

nlohmann::json limit_warnings(const RobotModel& model, const VecX& q) {
  nlohmann::json w = nlohmann::json::array();
  for (int i = 0; i < model.nq; ++i) {
    const JointLimits& l = model.limits[i];
    if (q[i] < l.q_min || q[i] > l.q_max) {
      std::ostringstream os;
      os << "joint " << model.joint_names[i] << " = " << q[i] << " rad is outside its limits [" << l.q_min
         << ", " << l.q_max << "] rad";
      w.push_back(os.str());
    }
  }
  return w;
}

nlohmann::json to_json(const VecX& v) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) j.push_back(v[i]);
  return j;
}

nlohmann::json to_json(const Eigen::MatrixXd& m) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) j.push_back(to_json(VecX(m.row(r).transpose())));
  return j;
}

nlohmann::json axis_names(const RobotModel& m, uint64_t mask) {
  nlohmann::json names = nlohmann::json::array();
  for (int i = 0; i < m.nq; ++i)
    if ((mask >> i) & 1) names.push_back(m.joint_names[i]);
  return names;
}

nlohmann::json message_json(const RcsMessage& msg) {
  return {{"severity", severity_name(msg.severity)},
          {"code", static_cast<int>(msg.code)},
          {"motion", msg.motion},
          {"text", msg.text}};
}

nlohmann::json pose_json(const Iso3& X) {
  return {{"T", to_json(Eigen::MatrixXd(X.matrix()))},
          {"position", to_json(VecX(X.translation()))},
          {"abc_deg", to_json(VecX(abc_deg_from_pose(X)))},
          {"quaternion_wxyz", to_json(VecX(quaternion_wxyz(X.linear())))}};
}

void print_json(const nlohmann::json& j) {
  std::cout << j.dump(2) << "\n";
}

void write_text_file(const std::string& path, const std::string& flag, const std::string& text) {
  std::ofstream out(path);
  if (!out) throw UsageError(flag + ": cannot write " + path);
  out << text;
  if (!out) throw std::runtime_error(flag + ": writing " + path + " failed");
}

}  // namespace rds::cli
