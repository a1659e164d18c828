#pragma once
// JsonNode: read-only view of a JSON value that knows its JSON pointer, so every failure can say where it is.
// Typed getters throw JsonError (pointer + what); loaders catch it once and turn it into an Error with the
// file name. Shared by the model loader now and by program / job-spec loaders later.
#include <initializer_list>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/core/types.hpp"

namespace rds {

class JsonError : public std::runtime_error {
 public:
  JsonError(std::string pointer, const std::string& what)
      : std::runtime_error(what), pointer_(std::move(pointer)) {}
  const std::string& pointer() const { return pointer_; }

 private:
  std::string pointer_;
};

class JsonNode {
 public:
  JsonNode(const nlohmann::json& value, std::string pointer) : j_(&value), pointer_(std::move(pointer)) {}

  const std::string& pointer() const { return pointer_; }
  const nlohmann::json& raw() const { return *j_; }
  [[noreturn]] void fail(const std::string& what) const { throw JsonError(pointer_, what); }

  // Objects.
  JsonNode at(std::string_view key) const;                   // required member
  std::optional<JsonNode> find(std::string_view key) const;  // optional member
  bool has(std::string_view key) const;
  // Fails on any member not in `allowed` (typos must not pass silently). "note" is always allowed.
  void only_keys(std::initializer_list<std::string_view> allowed) const;
  std::vector<std::string> keys() const;

  // Arrays.
  size_t size() const;  // fails unless an array
  JsonNode at(size_t index) const;

  // Scalars. number() fails on non-numbers and on non-finite values.
  double number() const;
  double number(std::string_view key) const { return at(key).number(); }
  // An integer in [lo, hi], read exactly (4294967303 is not 7, 1.5 is not an integer).
  long long integer(long long lo, long long hi) const;
  std::string string() const;
  bool boolean() const;
  // An array of exactly `n` finite numbers (n = 0: any length ≥ 1).
  std::vector<double> numbers(size_t n = 0) const;
  Vec3 vec3() const;
  // The value as a message shows it: JSON text on one line, at most ~80 bytes.
  std::string shown() const;

 private:
  void expect_object() const;
  const nlohmann::json* j_;
  std::string pointer_;
};

// Parses text: a syntax error, a number beyond double and a nesting deeper than kMaxJsonDepth become a
// message with line and column; a key given twice in one object is refused with its pointer (JSON leaves
// duplicates undefined and nlohmann would silently keep the last, so a first "mass_kg": -3 could hide).
inline constexpr int kMaxJsonDepth = 64;
nlohmann::json parse_json_text(std::string_view text, const std::string& origin);

// "<origin>: <pointer>: <what>" (pointer "" → "/" shown as the document root), on one line (one_line).
std::string located_message(const std::string& origin, const JsonError& e);

}  // namespace rds
