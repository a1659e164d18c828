#include "sim/model/json_reader.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "sim/core/input_text.hpp"

namespace rds {
namespace {

std::string escape_token(std::string_view key) {  // RFC 6901
  std::string out;
  for (char c : key) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

std::string type_name(const nlohmann::json& j) {
  if (j.is_number()) return "a number";
  if (j.is_string()) return "a string";
  if (j.is_boolean()) return "a boolean";
  if (j.is_array()) return "an array";
  if (j.is_object()) return "an object";
  return "null";
}

}  // namespace

void JsonNode::expect_object() const {
  if (!j_->is_object()) fail("expected an object, got " + type_name(*j_));
}

JsonNode JsonNode::at(std::string_view key) const {
  expect_object();
  auto it = j_->find(key);
  if (it == j_->end()) fail("missing required field \"" + std::string(key) + "\"");
  return JsonNode(*it, pointer_ + "/" + escape_token(key));
}

std::optional<JsonNode> JsonNode::find(std::string_view key) const {
  expect_object();
  auto it = j_->find(key);
  if (it == j_->end()) return std::nullopt;
  return JsonNode(*it, pointer_ + "/" + escape_token(key));
}

bool JsonNode::has(std::string_view key) const {
  return j_->is_object() && j_->contains(key);
}

void JsonNode::only_keys(std::initializer_list<std::string_view> allowed) const {
  expect_object();
  for (const auto& [key, value] : j_->items()) {
    if (key == "note") continue;
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string list;
    for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
    throw JsonError(pointer_ + "/" + escape_token(key), "unknown field (allowed here: " + list + ", note)");
  }
}

std::vector<std::string> JsonNode::keys() const {
  expect_object();
  std::vector<std::string> out;
  for (const auto& [key, value] : j_->items()) out.push_back(key);
  return out;
}

size_t JsonNode::size() const {
  if (!j_->is_array()) fail("expected an array, got " + type_name(*j_));
  return j_->size();
}

JsonNode JsonNode::at(size_t index) const {
  if (index >= size()) fail("index " + std::to_string(index) + " out of range");
  return JsonNode((*j_)[index], pointer_ + "/" + std::to_string(index));
}

double JsonNode::number() const {
  if (!j_->is_number()) fail("expected a number, got " + type_name(*j_));
  const double v = j_->get<double>();
  if (!std::isfinite(v)) fail("must be finite, got " + shown());
  return v;
}

long long JsonNode::integer(long long lo, long long hi) const {
  const std::string range = std::to_string(lo) + ".." + std::to_string(hi);
  if (!j_->is_number_integer()) fail("expected an integer in " + range + ", got " + shown());
  const bool in = j_->is_number_unsigned()
                      ? j_->get<unsigned long long>() <= static_cast<unsigned long long>(hi)
                      : j_->get<long long>() >= lo && j_->get<long long>() <= hi;
  if (!in) fail("must be an integer in " + range + ", got " + shown());
  return j_->get<long long>();
}

std::string JsonNode::string() const {
  if (!j_->is_string()) fail("expected a string, got " + type_name(*j_));
  return j_->get<std::string>();
}

bool JsonNode::boolean() const {
  if (!j_->is_boolean()) fail("expected true or false, got " + type_name(*j_));
  return j_->get<bool>();
}

std::vector<double> JsonNode::numbers(size_t n) const {
  const size_t len = size();
  if (n > 0 && len != n) fail("expected " + std::to_string(n) + " numbers, got " + std::to_string(len));
  if (n == 0 && len == 0) fail("expected at least one number, got an empty array");
  std::vector<double> out(len);
  for (size_t i = 0; i < len; ++i) out[i] = at(i).number();
  return out;
}

std::string JsonNode::shown() const {
  return one_line(j_->dump(), 80);
}

Vec3 JsonNode::vec3() const {
  const auto v = numbers(3);
  return {v[0], v[1], v[2]};
}

namespace {

std::string line_column(std::string_view text, size_t byte) {
  size_t line = 1, column = 1;
  for (size_t i = 0; i < std::min(byte, text.size()); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

// Builds the document from nlohmann's SAX events, refusing duplicate keys and deep nesting on the way. The
// containers open are a stack of (value, its pointer); a value goes into the innermost one.
class DomBuilder {
 public:
  using json = nlohmann::json;
  json root;
  std::string error_pointer, error;  // set when the builder stopped the parse

  bool null() { return put(nullptr); }
  bool boolean(bool v) { return put(v); }
  bool number_integer(json::number_integer_t v) { return put(v); }
  bool number_unsigned(json::number_unsigned_t v) { return put(v); }
  bool number_float(json::number_float_t v, const std::string&) { return put(v); }
  bool string(std::string& v) { return put(std::move(v)); }
  bool binary(json::binary_t&) { return stop("", "binary values are not JSON"); }
  bool start_object(std::size_t) { return open(json::object()); }
  bool start_array(std::size_t) { return open(json::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }
  bool key(std::string& k) {
    Level& top = stack_.back();
    if (top.value->contains(k))
      return stop(top.pointer + "/" + escape_token(k), "duplicate key: given twice in the same object");
    key_ = std::move(k);
    return true;
  }
  bool parse_error(std::size_t position, const std::string& token, const nlohmann::detail::exception& e) {
    position_ = position;
    token_size_ = token.size();
    message_ = e.what();
    return false;
  }
  size_t position_ = 0, token_size_ = 0;  // where the parser stopped, after the token it stopped at
  std::string message_;

 private:
  struct Level {
    json* value;
    std::string pointer;
  };
  std::vector<Level> stack_;
  std::string key_;

  bool stop(std::string pointer, std::string what) {
    error_pointer = std::move(pointer);
    error = std::move(what);
    return false;
  }
  // Where the next value goes and its pointer.
  std::pair<json*, std::string> slot() {
    if (stack_.empty()) return {&root, ""};
    Level& top = stack_.back();
    if (top.value->is_array()) {
      const std::string p = top.pointer + "/" + std::to_string(top.value->size());
      top.value->push_back(nullptr);
      return {&top.value->back(), p};
    }
    return {&(*top.value)[key_], top.pointer + "/" + escape_token(key_)};
  }
  bool put(json v) {
    *slot().first = std::move(v);
    return true;
  }
  bool open(json container) {
    auto [where, pointer] = slot();
    if (stack_.size() >= static_cast<size_t>(kMaxJsonDepth))
      return stop(pointer, "nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    *where = std::move(container);
    stack_.push_back({where, std::move(pointer)});
    return true;
  }
  bool close() {
    stack_.pop_back();
    return true;
  }
};

}  // namespace

nlohmann::json parse_json_text(std::string_view text, const std::string& origin) {
  DomBuilder b;
  if (nlohmann::json::sax_parse(text.begin(), text.end(), &b)) return std::move(b.root);
  if (!b.error.empty()) throw JsonError(b.error_pointer, b.error);
  // nlohmann's text: "[json.exception.parse_error.101] parse error at line 1, column 5: syntax error ..."
  std::string what = b.message_;
  for (const char* from : {"syntax error", "number overflow"})
    if (const auto pos = what.find(from); pos != std::string::npos) {
      what = what.substr(pos);
      break;
    }
  // A syntax error at the character it stopped at; a number too large at the number's first digit.
  size_t at = b.position_ == 0 ? 0 : b.position_ - 1;
  if (what.rfind("number overflow", 0) == 0) {
    what += " (numbers must be finite)";
    at = b.position_ >= b.token_size_ ? b.position_ - b.token_size_ : 0;
  }
  throw std::runtime_error(origin + ": " + line_column(text, at) + ": invalid JSON: " + one_line(what, 300));
}

std::string located_message(const std::string& origin, const JsonError& e) {
  // The pointer is cut on its own, so a 100 000-character key still leaves room for what is wrong.
  const std::string pointer = e.pointer().empty() ? std::string("/") : one_line(e.pointer(), 300);
  return one_line(origin + ": " + pointer + ": " + e.what());
}

}  // namespace rds
