#pragma once
// Shared pieces of the rds subcommands: argument parsing with one-line errors (exit 2), model loading, JSON
// output.
#include <algorithm>
#include <array>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "idl/security_file.hpp"
#include "sim/core/enum_names.hpp"
#include "sim/model/robot_model.hpp"
#include "sim/rcs/messages.hpp"

namespace rds::cli {

// Misuse of the command line or bad input: printed as "error: <what>" on stderr, exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// "a,b,c" → plain decimal numbers (parse_decimal: no hex, nan or inf); `flag` names the option in messages.
// expected = 0: any count ≥ 1 (at most 1000).
VecX parse_vector(const std::string& text, const std::string& flag, int expected = 0);
Vec3 parse_vec3(const std::string& text, const std::string& flag);

// Loads and validates a model, or throws UsageError with the loader's located message.
RobotModelPtr load_model_or_throw(const std::string& path);

// A copy of the model with another world gravity [m/s²] (--gravity), checked as the model file's is.
RobotModelPtr with_gravity(const RobotModelPtr& model, const Vec3& gravity);

// Joint inputs of the dynamics within their bounds (check_joint_inputs), else UsageError naming the flag.
// `kind` is which of q, qd, qdd, tau the values are.
enum class JointInput { Q, Qd, Qdd, Tau };
void check_joint_input(const RobotModel& model, const VecX& values, JointInput kind, const std::string& flag);
// A tool wrench [N, N·m] within check_wrench's bounds, else UsageError naming the flag.
void check_wrench_input(const Vec6& wrench, const std::string& flag);

// Every numeric option of every subcommand takes only plain decimal text (CLI11 alone would read "nan",
// "inf" and hex floats); misuse is exit 2 naming the flag.
void strict_numbers(CLI::App& app);

// An option taking one of an enum's names (its table, sim/core/enum_names.hpp), stored as the enum; any other
// word is misuse (exit 2) listing the names. `except`: names of the table this option does not take.
template <class E, size_t N>
CLI::Option* add_enum_option(CLI::App* app, const std::string& flag, E& value,
                             const std::array<EnumName<E>, N>& table, const std::string& help,
                             std::initializer_list<E> except = {}) {
  std::vector<std::string> names;
  for (const EnumName<E>& e : table)
    if (std::find(except.begin(), except.end(), e.value) == except.end()) names.emplace_back(e.name);
  return app
      ->add_option_function<std::string>(
          flag, [&value, &table](const std::string& name) { value = *value_in(table, name); }, help)
      ->check(CLI::IsMember(names));
}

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

// "[#########.....]": `done` of `total` as a bar of `width` characters (the progress lines on a terminal).
std::string progress_bar(size_t done, size_t total, int width = 30);

// Prints j on stdout. A result is never printed with a non-finite number (JSON would show null): that throws
// naming the field, exit 1.
void print_json(const nlohmann::json& j);
// The first field of j holding a non-finite number, as a JSON pointer; "" when there is none.
std::string non_finite_field(const nlohmann::json& j, const std::string& pointer = "");

// A file the CLI writes (a trace, a plot). Every failure — opening, writing, the final flush and close —
// throws naming the flag, the file and the OS reason ("--out: writing /dev/full failed: No space left on
// device"); a regular file that could not be written completely is removed (nothing half-written stays).
class OutputFile {
 public:
  OutputFile() = default;
  OutputFile(const std::string& path, const std::string& flag);
  ~OutputFile();
  explicit operator bool() const { return out_.is_open(); }
  std::ostream& operator*() { return out_; }
  void close();  // flush, close, check

 private:
  [[noreturn]] void failed(const char* doing);
  std::ofstream out_;
  std::string path_, flag_;
};

// Writes `text` to `path` (a plot, a report) through an OutputFile.
void write_text_file(const std::string& path, const std::string& flag, const std::string& text);

// The DDS side of a command line, whatever its DDS vendor (rds, rds-fastdds):
// the domain of --domain (`flag` ≥ 0), else $RDS_DOMAIN, else 0; a bad $RDS_DOMAIN is a UsageError.
int dds_domain(int flag);
// The identity file of --secure (`flag`), else $RDS_SECURE ("": none), checked: a bad file is a UsageError
// naming where it came from. The identity as read, or none.
std::optional<wire::Security> dds_security(const std::string& flag, std::string* path = nullptr);

}  // namespace rds::cli
