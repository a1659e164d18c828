#include "client_cpp/cli/cli_util.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <vector>

#include "sim/core/input_text.hpp"
#include "sim/core/pose.hpp"
#include "sim/dynamics/state_check.hpp"
#include "sim/model/load_model.hpp"
#include "sim/model/validate_model.hpp"

namespace rds::cli {

VecX parse_vector(const std::string& text, const std::string& flag, int expected) {
  std::vector<double> values;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const std::optional<double> v = parse_decimal(item);
    if (!v)
      throw UsageError(flag + ": " + quoted_value(item) +
                       " is not a finite decimal number (expected comma-separated numbers)");
    values.push_back(*v);
    if (values.size() > 1000) throw UsageError(flag + ": more than 1000 values");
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
  if (auto bad = validate_model(copy)) throw UsageError("--gravity: " + bad->what);
  return std::make_shared<const RobotModel>(std::move(copy));
}

void check_joint_input(const RobotModel& model, const VecX& v, JointInput kind, const std::string& flag) {
  const VecX none;
  const std::string bad =
      check_joint_inputs(model, kind == JointInput::Q ? v : none, kind == JointInput::Qd ? v : none,
                         kind == JointInput::Qdd ? v : none, kind == JointInput::Tau ? v : none);
  if (!bad.empty()) throw UsageError(flag + bad.substr(bad.find(':')));
}

void check_wrench_input(const Vec6& wrench, const std::string& flag) {
  if (const std::string bad = check_wrench(wrench); !bad.empty()) throw UsageError(flag + ": " + bad);
}

namespace {

bool strict_integer(const std::string& s) {
  size_t i = s.size() > 0 && (s[0] == '-' || s[0] == '+') ? 1 : 0;
  if (i == s.size() || s.size() > 19) return false;
  for (; i < s.size(); ++i)
    if (s[i] < '0' || s[i] > '9') return false;
  return true;
}

void add_number_checks(CLI::App* app) {
  const CLI::Validator decimal(
      [](std::string& s) {
        return parse_decimal(s) ? std::string()
                                : "\"" + one_line(s, 40) + "\" is not a finite decimal number";
      },
      "DECIMAL");
  const CLI::Validator integer(
      [](std::string& s) {
        return strict_integer(s) ? std::string() : "\"" + one_line(s, 40) + "\" is not an integer";
      },
      "INTEGER");
  for (CLI::Option* opt : app->get_options()) {
    const std::string type = opt->get_type_name();
    // CLI11 appends its checks' descriptions to the type name ("FLOAT:FLOAT in [...]").
    if (type.rfind("FLOAT", 0) == 0) opt->check(decimal);
    if (type.rfind("INT", 0) == 0 || type.rfind("UINT", 0) == 0) opt->check(integer);
  }
  for (CLI::App* sub : app->get_subcommands({})) add_number_checks(sub);
}

}  // namespace

void strict_numbers(CLI::App& app) {
  add_number_checks(&app);
}

VecX joint_vector(const RobotModel& model, const std::string& q_text, const std::string& pose_name,
                  const std::string& flag) {
  if (!q_text.empty() && !pose_name.empty()) throw UsageError("give either " + flag + " or --pose, not both");
  if (!pose_name.empty()) {
    auto it = model.poses.find(pose_name);
    if (it == model.poses.end()) {
      std::string names;
      for (const auto& [name, q] : model.poses) names += (names.empty() ? "" : ", ") + name;
      throw UsageError("--pose: model " + model.name + " has no pose " + quoted_value(pose_name) +
                       " (it has: " + names + ")");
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
  return {{"severity", to_string(msg.severity)},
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

std::string non_finite_field(const nlohmann::json& j, const std::string& pointer) {
  if (j.is_number_float()) return std::isfinite(j.get<double>()) ? "" : (pointer.empty() ? "/" : pointer);
  if (j.is_array()) {
    for (size_t i = 0; i < j.size(); ++i)
      if (std::string bad = non_finite_field(j[i], pointer + "/" + std::to_string(i)); !bad.empty())
        return bad;
  } else if (j.is_object()) {
    for (const auto& [key, value] : j.items())
      if (std::string bad = non_finite_field(value, pointer + "/" + key); !bad.empty()) return bad;
  }
  return {};
}

void print_json(const nlohmann::json& j) {
  if (const std::string bad = non_finite_field(j); !bad.empty())
    throw std::runtime_error("the result has a non-finite number at " + bad +
                             " (the inputs are beyond what double arithmetic can answer)");
  // (A string that is not UTF-8, from an older server's store, prints as U+FFFD rather than end the command.)
  std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
}

OutputFile::OutputFile(const std::string& path, const std::string& flag) : path_(path), flag_(flag) {
  out_.open(path, std::ios::binary | std::ios::trunc);
  if (!out_) throw UsageError(flag + ": cannot write " + path + ": " + std::strerror(errno));
  errno = 0;
}

OutputFile::~OutputFile() {
  if (out_.is_open()) out_.close();  // an exception is on its way; close() reports the normal end
}

void OutputFile::failed(const char* doing) {
  const int err = errno;
  out_.close();
  struct stat st {};
  if (::stat(path_.c_str(), &st) == 0 && S_ISREG(st.st_mode)) std::remove(path_.c_str());
  throw std::runtime_error(flag_ + ": " + doing + " " + path_ +
                           " failed: " + (err ? std::strerror(err) : "the stream failed"));
}

void OutputFile::close() {
  if (!out_.is_open()) return;
  out_.flush();  // errno still holds the reason of a failed write before (it was 0 after opening)
  if (!out_) failed("writing");
  out_.close();
  if (!out_) failed("closing");
}

void write_text_file(const std::string& path, const std::string& flag, const std::string& text) {
  OutputFile out(path, flag);
  *out << text;
  out.close();
}

std::string progress_bar(size_t done, size_t total, int width) {
  const size_t filled = std::min(done, total) * static_cast<size_t>(width) / std::max<size_t>(total, 1);
  return std::string("[").append(filled, '#').append(static_cast<size_t>(width) - filled, '.').append("]");
}

int dds_domain(int flag) {
  if (flag >= 0) return flag;
  const char* env = std::getenv("RDS_DOMAIN");
  if (!env) return 0;
  const std::optional<double> d = parse_decimal(env);
  if (!d || *d < 0 || *d > 232 || *d != static_cast<int>(*d))
    throw UsageError("RDS_DOMAIN: must be a domain id in [0, 232] (got " + quoted_value(env) + ")");
  return static_cast<int>(*d);
}

std::optional<wire::Security> dds_security(const std::string& flag, std::string* path) {
  const char* env = std::getenv("RDS_SECURE");
  const std::string file = !flag.empty() ? flag : env ? env : "";
  if (path) *path = file;
  if (file.empty()) return std::nullopt;
  auto s = wire::read_security_file(file);
  if (!s) throw UsageError((flag.empty() ? "RDS_SECURE: " : "--secure: ") + s.error());
  return std::move(s).value();
}

}  // namespace rds::cli
