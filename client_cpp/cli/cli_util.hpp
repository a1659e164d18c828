#pragma once
// Shared pieces of the rds subcommands: argument parsing with one-line errors (exit 2), model loading, JSON
// output.
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "sim/model/robot_model.hpp"
#include "sim/rcs/messages.hpp"

namespace rds::cli {

// Misuse of the command line or bad input: printed as "error: <what>" on stderr, exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// "a,b,c" → numbers; `flag` names the option in messages. expected = 0: any count ≥ 1.
VecX parse_vector(const std::string& text, const std::string& flag, int expected = 0);
Vec3 parse_vec3(const std::string& text, const std::string& flag);

// Loads and validates a model, or throws UsageError with the loader's located message.
RobotModelPtr load_model_or_throw(const std::string& path);

// A copy of the model with another world gravity [m/s²] (--gravity).
RobotModelPtr with_gravity(const RobotModelPtr& model, const Vec3& gravity);

// Joint vector from --q (radians) or a named pose of the model (--pose); exactly one must be given.
VecX joint_vector(const RobotModel& model, const std::string& q_text, const std::string& pose_name,
                  const std::string& flag = "--q");

// Warnings for joint values outside the model's position limits (the math is still done).
nlohmann::json limit_warnings(const RobotModel& model, const VecX& q);

// Bit mask (bit i = axis i) → the axes' names.
nlohmann::json axis_names(const RobotModel& model, uint64_t mask);
// {"severity", "code", "motion", "text"} of an interpolator / session message.
nlohmann::json message_json(const RcsMessage& message);

nlohmann::json to_json(const VecX& v);
nlohmann::json to_json(const Eigen::MatrixXd& m);  // row-major nested arrays
nlohmann::json pose_json(const Iso3& X);           // {"T", "position", "abc_deg", "quaternion_wxyz"}

void print_json(const nlohmann::json& j);

// Writes `text` to `path` (a plot, a report); the errors name the flag that gave the path.
void write_text_file(const std::string& path, const std::string& flag, const std::string& text);

}  // namespace rds::cli
