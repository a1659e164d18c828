#include "tests/mutation/json_mutator.hpp"

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <optional>
#include <utility>

#include <nlohmann/json.hpp>

namespace rds::mutation {

uint64_t Rng::next() {
  uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

uint64_t Rng::below(uint64_t n) {  // the high 64 bits of next() * n, from 32-bit halves (portable)
  const uint64_t x = next();
  const uint64_t x_lo = x & 0xffffffffULL, x_hi = x >> 32, n_lo = n & 0xffffffffULL, n_hi = n >> 32;
  const uint64_t lo_lo = x_lo * n_lo, hi_lo = x_hi * n_lo, lo_hi = x_lo * n_hi, hi_hi = x_hi * n_hi;
  const uint64_t cross = (lo_lo >> 32) + (hi_lo & 0xffffffffULL) + lo_hi;
  return hi_hi + (hi_lo >> 32) + (cross >> 32);
}

uint64_t mix_seed(uint64_t a, uint64_t b) {
  Rng r(a ^ (b * 0xd1b54a32d192ed03ULL));
  r.next();
  return r.next() ^ b;
}

const char* mutation_kind_name(MutationKind k) {
  switch (k) {
    case MutationKind::NumberSpecial:
      return "number-special";
    case MutationKind::NumberScale:
      return "number-scale";
    case MutationKind::NumberRawToken:
      return "number-raw-token";
    case MutationKind::TypeChange:
      return "type-change";
    case MutationKind::KeyDelete:
      return "key-delete";
    case MutationKind::KeyUnknown:
      return "key-unknown";
    case MutationKind::KeyDuplicate:
      return "key-duplicate";
    case MutationKind::KeyControl:
      return "key-control-chars";
    case MutationKind::KeyHuge:
      return "key-huge";
    case MutationKind::ArrayDelete:
      return "array-delete";
    case MutationKind::ArrayDuplicate:
      return "array-duplicate";
    case MutationKind::ArrayEmpty:
      return "array-empty";
    case MutationKind::ArrayHuge:
      return "array-huge";
    case MutationKind::StringHuge:
      return "string-huge";
    case MutationKind::StringControl:
      return "string-control-chars";
    case MutationKind::Truncate:
      return "truncate";
    case MutationKind::DeepNesting:
      return "deep-nesting";
    case MutationKind::EmptyFile:
      return "empty-file";
    case MutationKind::ByteFlip:
      return "byte-flip";
    case MutationKind::JointCount:
      return "joint-count";
    case MutationKind::MotionFlood:
      return "motion-flood";
    case MutationKind::WaitHuge:
      return "wait-extreme";
    case MutationKind::SpeedTiny:
      return "speed-tiny";
    case MutationKind::OverrideTiny:
      return "override-tiny";
    case MutationKind::IpoExtreme:
      return "ipo-extreme";
    case MutationKind::StatusTurnExtreme:
      return "status-turn-extreme";
    case MutationKind::Unreachable:
      return "unreachable-target";
    case MutationKind::NumberNudge:
      return "number-nudge";
    case MutationKind::MotionReorder:
      return "motion-reorder";
    case MutationKind::TargetNudge:
      return "target-nudge";
    case MutationKind::ApproxEdge:
      return "approx-edge";
    case MutationKind::PlannerSwitch:
      return "planner-switch";
    case MutationKind::SpeedEdge:
      return "speed-edge";
  }
  return "?";
}

namespace {

using Json = nlohmann::ordered_json;
using Pointer = Json::json_pointer;

constexpr std::string_view kPlaceholderPrefix = "@@RDS_MUT_";
constexpr size_t kMaxFileBytes = 1'500'000;  // files stay < 2 MB
constexpr size_t kHugeArray = 10'000;
constexpr size_t kHugeString = 100'000;
constexpr size_t kMaxVariantBytes = 1'900'000;

const std::vector<std::string> kSpecialNumbers = {
    "0",     "-0.0",   "-1",    "1e-308",     "5e-324",      "1e-12",      "1e12",
    "1e300", "-1e300", "1e308", "4294967303", "-4294967297", "2147483648", "9007199254740993"};
const std::vector<std::string> kRawTokens = {"1e999", "-1e999", "NaN", "Infinity", "-Infinity",
                                             "0x10",  "+1",     "01",  ".5"};
const std::vector<std::string> kControlTexts = {
    "\n", "\r", "\t", std::string("\0", 1), "\x1b[31m", "\r\n", "x\nerror: forged", "\nerror: forged line"};
const std::vector<std::string> kUnknownKeys = {"x",    "",      "unknown", "mass",  "velcp",    "Note",
                                               "NOTE", "note ", " name",   "type ", "\xc3\xa9", "__proto__"};

bool is_placeholder(const std::string& s) {
  return s.compare(0, kPlaceholderPrefix.size(), kPlaceholderPrefix) == 0;
}

std::string show(const Pointer& p) {
  const std::string s = p.to_string();
  return s.empty() ? "/" : s;
}

// A short, one-line rendering of a value for descriptions.
std::string brief(const Json& j) {
  std::string s = j.dump();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

// The shortest text that reads back as v (0.9, not 0.90000000000000002).
std::string format_double(double v) {
  char buf[40];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

const char* type_word(const Json& j) {
  if (j.is_number_integer()) return "integer";
  if (j.is_number()) return "number";
  if (j.is_string()) return "string";
  if (j.is_array()) return "array";
  if (j.is_object()) return "object";
  if (j.is_boolean()) return "bool";
  return "null";
}

// A copy of object `obj` with `key` renamed to `renamed` in place (order kept).
Json rename_key(const Json& obj, const std::string& key, const std::string& renamed) {
  Json out = Json::object();
  for (auto it = obj.begin(); it != obj.end(); ++it) out[it.key() == key ? renamed : it.key()] = it.value();
  return out;
}

// A copy of object `obj` with `key: value` inserted before position `pos`.
Json insert_key(const Json& obj, size_t pos, const std::string& key, const Json& value) {
  Json out = Json::object();
  size_t i = 0;
  for (auto it = obj.begin(); it != obj.end(); ++it, ++i) {
    if (i == pos) out[key] = value;
    out[it.key()] = it.value();
  }
  if (pos >= obj.size()) out[key] = value;
  return out;
}

class Mutator {
 public:
  Mutator(uint64_t seed, std::string_view base, BaseKind kind)
      : rng_(seed), doc_(Json::parse(base.begin(), base.end())), kind_(kind) {}

  bool whole_text(MutationKind k) const {
    return k == MutationKind::Truncate || k == MutationKind::ByteFlip || k == MutationKind::EmptyFile;
  }

  // Applies one mutation; false when the document has no place for it.
  bool apply(MutationKind k) {
    if (whole_text(k)) {
      if (text_mutation_) return false;
      text_mutation_ = k;
      kinds_.push_back(k);
      return true;
    }
    const size_t before = desc_.size();
    const bool ok = apply_tree(k);
    if (ok) {
      kinds_.push_back(k);
      if (desc_.size() == before) desc_.push_back(mutation_kind_name(k));
    }
    return ok;
  }

  Variant finish() {
    Variant v;
    v.kinds = kinds_;
    if (text_mutation_ == MutationKind::EmptyFile) {
      v.text = rng_.chance(80) ? "" : "\n";
      v.description = v.text.empty() ? "empty-file" : "empty-file (one newline)";
      v.kinds = {MutationKind::EmptyFile};
      return v;
    }
    std::string text = doc_.dump(2) + "\n";
    for (const auto& [placeholder, replacement] : raw_) {
      const std::string quoted = "\"" + placeholder + "\"";
      const size_t at = text.find(quoted);
      if (at != std::string::npos) text.replace(at, quoted.size(), replacement);
    }
    if (text_mutation_ == MutationKind::Truncate) {
      const size_t cut = text.empty() ? 0 : rng_.below(text.size());
      desc_.push_back("truncate at byte " + std::to_string(cut) + " of " + std::to_string(text.size()));
      text.resize(cut);
    } else if (text_mutation_ == MutationKind::ByteFlip && !text.empty()) {
      const int flips = 1 + static_cast<int>(rng_.below(8));
      std::string d = "byte-flip";
      for (int i = 0; i < flips; ++i) {
        const size_t at = rng_.below(text.size());
        const unsigned char old = static_cast<unsigned char>(text[at]);
        const unsigned char now = static_cast<unsigned char>(old ^ (1 + rng_.below(255)));
        text[at] = static_cast<char>(now);
        if (i < 3) {
          char buf[64];
          std::snprintf(buf, sizeof buf, "%s byte %zu 0x%02x->0x%02x", i == 0 ? "" : ",", at, old, now);
          d += buf;
        }
      }
      if (flips > 3) d += " (+" + std::to_string(flips - 3) + " more)";
      desc_.push_back(d);
    }
    v.text = std::move(text);
    for (size_t i = 0; i < desc_.size(); ++i) v.description += (i ? "; " : "") + desc_[i];
    return v;
  }

 private:
  struct Node {
    Pointer ptr;
    bool has_placeholder;
  };

  // Every node of the tree, children before their parent; has_placeholder marks subtrees already mutated
  // textually (they are left alone, or the raw text would be lost).
  bool collect(const Json& j, const Pointer& p, std::vector<Node>& out) const {
    bool mark = false;
    if (j.is_string()) {
      mark = is_placeholder(j.get_ref<const std::string&>());
    } else if (j.is_object()) {
      for (auto it = j.begin(); it != j.end(); ++it) {
        mark |= is_placeholder(it.key());
        mark |= collect(it.value(), p / it.key(), out);
      }
    } else if (j.is_array()) {
      for (size_t i = 0; i < j.size(); ++i) mark |= collect(j[i], p / i, out);
    }
    out.push_back({p, mark});
    return mark;
  }

  std::optional<Pointer> pick(const std::function<bool(const Json&, const Pointer&)>& pred) {
    std::vector<Node> all;
    collect(doc_, Pointer(), all);
    std::vector<Pointer> ok;
    for (const Node& n : all)
      if (!n.has_placeholder && pred(doc_.at(n.ptr), n.ptr)) ok.push_back(n.ptr);
    if (ok.empty()) return std::nullopt;
    return rng_.pick(ok);
  }

  // A placeholder string whose quoted form is replaced by `raw` in the final text.
  std::string placeholder(std::string raw) {
    std::string p = std::string(kPlaceholderPrefix) + std::to_string(raw_.size()) + "@@";
    raw_.emplace_back(p, std::move(raw));
    return p;
  }

  void set_raw(const Pointer& p, const std::string& raw) { doc_.at(p) = placeholder(raw); }

  static bool not_root(const Pointer& p) { return !p.empty(); }

  std::string control_text() { return rng_.pick(kControlTexts); }

  // The object holding the program's motions, or nullptr.
  Json* motions() {
    if (!doc_.is_object() || !doc_.contains("motions") || !doc_["motions"].is_array()) return nullptr;
    return &doc_["motions"];
  }

  // Indices of the motions that move (not WAIT).
  std::vector<size_t> moving_motions() {
    std::vector<size_t> out;
    if (Json* m = motions())
      for (size_t i = 0; i < m->size(); ++i)
        if ((*m)[i].is_object() && (*m)[i].value("type", Json()) != "WAIT") out.push_back(i);
    return out;
  }

  // A speed key (or planner, ori) on the defaults or on one moving motion.
  void set_speed_key(const std::string& key, const Json& v) {
    const std::vector<size_t> moving = moving_motions();
    if (moving.empty() || rng_.chance(40)) {
      object_at("defaults")[key] = v;
      desc_.push_back(std::string(mutation_kind_name(current_)) + " /defaults/" + key + " -> " + v.dump());
    } else {
      const size_t i = rng_.pick(moving);
      (*motions())[i][key] = v;
      desc_.push_back(std::string(mutation_kind_name(current_)) + " /motions/" + std::to_string(i) + "/" +
                      key + " -> " + v.dump());
    }
  }

  Json& object_at(const char* key) {  // doc_[key], made an object if it is missing or not one
    if (!doc_.contains(key) || !doc_[key].is_object()) doc_[key] = Json::object();
    return doc_[key];
  }

  bool apply_tree(MutationKind k) {
    current_ = k;
    switch (k) {
      case MutationKind::NumberSpecial: {
        auto p = pick([](const Json& j, const Pointer&) { return j.is_number(); });
        if (!p) return false;
        std::vector<std::string> choices = kSpecialNumbers;
        if (doc_.at(*p).is_number_integer()) choices.push_back("1.5");
        const std::string v = rng_.pick(choices);
        desc_.push_back("number-special " + show(*p) + ": " + brief(doc_.at(*p)) + " -> " + v);
        set_raw(*p, v);
        return true;
      }
      case MutationKind::NumberScale: {
        auto p = pick([](const Json& j, const Pointer&) { return j.is_number(); });
        if (!p) return false;
        const bool up = rng_.chance(50);
        const std::string v = format_double(doc_.at(*p).get<double>() * (up ? 1e6 : 1e-6));
        desc_.push_back("number-scale " + show(*p) + ": " + brief(doc_.at(*p)) + (up ? " x1e6" : " x1e-6") +
                        " -> " + v);
        set_raw(*p, v);
        return true;
      }
      case MutationKind::NumberRawToken: {
        auto p = pick([](const Json& j, const Pointer&) { return j.is_number(); });
        if (!p) return false;
        const std::string v = rng_.pick(kRawTokens);
        desc_.push_back("number-raw-token " + show(*p) + ": " + brief(doc_.at(*p)) + " -> " + v);
        set_raw(*p, v);
        return true;
      }
      case MutationKind::TypeChange: {
        auto p = pick([](const Json&, const Pointer& ptr) { return not_root(ptr); });
        if (!p) return false;
        Json& j = doc_.at(*p);
        const std::string from = type_word(j);
        Json now;
        for (int tries = 0; tries < 8; ++tries) {
          switch (rng_.below(6)) {
            case 0:
              now = j.is_string() ? Json(1) : Json(j.is_number() ? j.dump() : brief(j));
              break;
            case 1:
              now = j.is_number() ? Json("1") : Json(rng_.pick(std::vector<int>{0, 1, -1, 3}));
              break;
            case 2:
              now = Json::array({j});
              break;
            case 3:
              now = Json::object({{"value", j}});
              break;
            case 4:
              now = nullptr;
              break;
            default:
              now = rng_.chance(50);
              break;
          }
          if (std::string(type_word(now)) != from) break;
        }
        desc_.push_back("type-change " + show(*p) + ": " + from + " " + brief(j) + " -> " + brief(now));
        j = now;
        return true;
      }
      case MutationKind::KeyDelete: {
        auto p = pick([](const Json& j, const Pointer&) { return j.is_object() && !j.empty(); });
        if (!p) return false;
        Json& obj = doc_.at(*p);
        auto it = obj.begin();
        std::advance(it, rng_.below(obj.size()));
        desc_.push_back("key-delete " + show(*p / it.key()));
        obj.erase(it.key());
        return true;
      }
      case MutationKind::KeyUnknown: {
        auto p = pick([](const Json& j, const Pointer&) { return j.is_object(); });
        if (!p) return false;
        Json& obj = doc_.at(*p);
        std::string key = rng_.pick(kUnknownKeys);
        while (obj.contains(key)) key += "_";
        const std::vector<Json> values = {Json(1),        Json("x"),     Json(nullptr),
                                          Json::object(), Json::array(), Json(true)};
        const Json value = rng_.pick(values);
        desc_.push_back("key-unknown " + show(*p) + ": + " + Json(key).dump() + ": " + value.dump());
        obj = insert_key(obj, rng_.below(obj.size() + 1), key, value);
        return true;
      }
      case MutationKind::KeyDuplicate: {
        auto p = pick([](const Json& j, const Pointer&) { return j.is_object() && !j.empty(); });
        if (!p) return false;
        Json& obj = doc_.at(*p);
        auto it = obj.begin();
        std::advance(it, rng_.below(obj.size()));
        const std::string key = it.key();
        const Json value = it.value();
        std::string other =
            value.is_number()
                ? rng_.pick(kSpecialNumbers)
                : rng_.pick(std::vector<std::string>{"-3", "\"x\"", "null", "[]", "{}", "true"});
        const std::string quoted = Json(key).dump();
        const std::string ph = placeholder("");
        const bool mutated_first = rng_.chance(50);  // nlohmann keeps the last one
        if (mutated_first) {
          raw_.back().second = quoted + ": " + other + ", " + quoted;
          desc_.push_back("key-duplicate " + show(*p / key) + ": " + other + " then " + brief(value) +
                          " (last wins in nlohmann)");
        } else {
          raw_.back().second = quoted + ": " + value.dump() + ", " + quoted;
          desc_.push_back("key-duplicate " + show(*p / key) + ": " + brief(value) + " then " + other +
                          " (last wins in nlohmann)");
        }
        obj = rename_key(obj, key, ph);
        if (!mutated_first) obj[ph] = placeholder(other);
        return true;
      }
      case MutationKind::KeyControl:
      case MutationKind::KeyHuge: {
        auto p = pick([](const Json& j, const Pointer&) { return j.is_object() && !j.empty(); });
        if (!p) return false;
        Json& obj = doc_.at(*p);
        auto it = obj.begin();
        std::advance(it, rng_.below(obj.size()));
        const std::string key = it.key();
        std::string renamed;
        if (k == MutationKind::KeyHuge) {
          while (renamed.size() < kHugeString) renamed += key.empty() ? "k" : key;
          renamed.resize(kHugeString);
        } else {
          const std::string c = control_text();
          const uint64_t where = rng_.below(3);
          renamed = where == 0 ? key + c : where == 1 ? c + key : c;
        }
        if (obj.contains(renamed)) return false;
        if (k == MutationKind::KeyHuge)
          desc_.push_back("key-huge " + show(*p / key) + " -> " + std::to_string(renamed.size()) + " chars");
        else
          desc_.push_back("key-control-chars " + show(*p / key) + " -> " + Json(renamed).dump());
        obj = rename_key(obj, key, renamed);
        return true;
      }
      case MutationKind::ArrayDelete:
      case MutationKind::ArrayDuplicate: {
        auto p = pick([](const Json& j, const Pointer&) { return j.is_array() && !j.empty(); });
        if (!p) return false;
        Json& a = doc_.at(*p);
        const size_t i = rng_.below(a.size());
        if (k == MutationKind::ArrayDelete) {
          desc_.push_back("array-delete " + show(*p / i));
          a.erase(a.begin() + static_cast<std::ptrdiff_t>(i));
        } else {
          desc_.push_back("array-duplicate " + show(*p / i));
          const Json copy = a[i];
          a.insert(a.begin() + static_cast<std::ptrdiff_t>(i), copy);
        }
        return true;
      }
      case MutationKind::ArrayEmpty: {
        auto p = pick([](const Json& j, const Pointer&) { return j.is_array() && !j.empty(); });
        if (!p) return false;
        desc_.push_back("array-empty " + show(*p));
        doc_.at(*p) = Json::array();
        return true;
      }
      case MutationKind::ArrayHuge: {
        auto p = pick([](const Json& j, const Pointer&) { return j.is_array(); });
        if (!p) return false;
        Json& a = doc_.at(*p);
        const Json elements = a.empty() ? Json::array({0}) : a;
        const size_t each = elements.dump(2).size() * 3 / (2 * elements.size()) + 4;  // indented, deeper
        size_t n = std::max<size_t>(100, std::min(kHugeArray, kMaxFileBytes / each));
        // Many real motions cost real time (~8 ms each in the ASan build): a long program, not a hang.
        if (kind_ == BaseKind::Program && p->to_string() == "/motions") n = std::min<size_t>(n, 150);
        Json out = Json::array();
        for (size_t i = 0; i < n; ++i) out.push_back(elements[i % elements.size()]);
        desc_.push_back("array-huge " + show(*p) + ": " + std::to_string(a.size()) + " -> " +
                        std::to_string(n) + " elements");
        a = std::move(out);
        return true;
      }
      case MutationKind::StringHuge:
      case MutationKind::StringControl: {
        auto p = pick([](const Json& j, const Pointer&) { return j.is_string(); });
        if (!p) return false;
        Json& s = doc_.at(*p);
        const std::string old = s.get<std::string>();
        std::string now;
        if (k == MutationKind::StringHuge) {
          const std::string unit = rng_.chance(50) || old.empty() ? "x" : old;
          while (now.size() < kHugeString) now += unit;
          now.resize(kHugeString);
          desc_.push_back("string-huge " + show(*p) + " -> " + std::to_string(now.size()) + " chars");
        } else {
          const std::string c = control_text();
          const uint64_t where = rng_.below(3);
          now = where == 0 ? old + c : where == 1 ? c + old : c;
          desc_.push_back("string-control-chars " + show(*p) + ": " + brief(s) + " -> " + brief(Json(now)));
        }
        s = now;
        return true;
      }
      case MutationKind::DeepNesting: {
        auto p = pick([](const Json&, const Pointer& ptr) { return not_root(ptr); });
        if (!p) return false;
        std::string raw;
        const uint64_t form = rng_.below(3);
        if (form == 0) {
          raw.assign(100'000, '[');
          desc_.push_back("deep-nesting " + show(*p) + ": 100000 '[' unbalanced");
        } else if (form == 1) {
          raw = std::string(100'000, '[') + std::string(100'000, ']');
          desc_.push_back("deep-nesting " + show(*p) + ": 100000 '[' balanced");
        } else {
          for (int i = 0; i < 20'000; ++i) raw += "{\"a\":";
          raw += "1" + std::string(20'000, '}');
          desc_.push_back("deep-nesting " + show(*p) + ": 20000 nested objects");
        }
        set_raw(*p, raw);
        return true;
      }
      case MutationKind::JointCount: {
        if (kind_ != BaseKind::Model || !doc_.is_object() || !doc_.contains("joints") ||
            !doc_["joints"].is_array() || doc_["joints"].empty())
          return false;
        const Json joints = doc_["joints"];
        const size_t n = rng_.pick(std::vector<size_t>{1, 7, 64, 65, 200});
        Json out = Json::array();
        for (size_t i = 0; i < n; ++i) {
          Json j = joints[i % joints.size()];
          if (i >= joints.size() && j.is_object() && j.contains("name") && j["name"].is_string())
            j["name"] = j["name"].get<std::string>() + "_" + std::to_string(i + 1);
          out.push_back(j);
        }
        auto resize = [n](Json& a) {
          if (!a.is_array() || a.empty()) return;
          Json r = Json::array();
          for (size_t i = 0; i < n; ++i) r.push_back(a[i % a.size()]);
          a = r;
        };
        if (doc_.contains("home_deg")) resize(doc_["home_deg"]);
        if (doc_.contains("poses_deg") && doc_["poses_deg"].is_object())
          for (auto& [name, pose] : doc_["poses_deg"].items()) resize(pose);
        desc_.push_back("joint-count /joints: " + std::to_string(joints.size()) + " -> " + std::to_string(n) +
                        " (home_deg, poses_deg resized)");
        doc_["joints"] = std::move(out);
        return true;
      }
      case MutationKind::MotionFlood: {
        Json* m = motions();
        if (!m || m->empty()) return false;
        const size_t i = rng_.below(m->size());
        const size_t n = rng_.chance(50) ? 2000 : 300;
        const Json copy = (*m)[i];
        const size_t add = n > m->size() ? n - m->size() : 0;
        for (size_t c = 0; c < add; ++c) m->insert(m->begin() + static_cast<std::ptrdiff_t>(i), copy);
        desc_.push_back("motion-flood /motions/" + std::to_string(i) + " repeated to " +
                        std::to_string(m->size()) + " motions");
        return true;
      }
      case MutationKind::WaitHuge: {
        Json* m = motions();
        if (!m) return false;
        const std::string s = rng_.pick(std::vector<std::string>{"1e4", "86400", "1e6", "1e9", "1e300",
                                                                 "1.7976931348623157e308", "5e-324", "1e-308",
                                                                 "-1", "-0.0", "0"});
        std::vector<size_t> waits;
        for (size_t i = 0; i < m->size(); ++i)
          if ((*m)[i].is_object() && (*m)[i].value("type", Json()) == "WAIT") waits.push_back(i);
        if (!waits.empty() && rng_.chance(50)) {
          const size_t i = rng_.pick(waits);
          (*m)[i]["s"] = placeholder(s);
          desc_.push_back("wait-extreme /motions/" + std::to_string(i) + "/s -> " + s);
        } else {
          const size_t i = rng_.below(m->size() + 1);
          m->insert(m->begin() + static_cast<std::ptrdiff_t>(i),
                    Json::object({{"type", "WAIT"}, {"s", placeholder(s)}}));
          desc_.push_back("wait-extreme /motions/" + std::to_string(i) + ": WAIT s=" + s + " inserted");
        }
        return true;
      }
      case MutationKind::SpeedTiny: {
        Json* m = motions();
        if (!m) return false;
        static const std::vector<std::string> keys = {"vel_cp",       "acc_cp",       "jerk_cp",
                                                      "vel_axis_pct", "acc_axis_pct", "jerk_axis_pct",
                                                      "vel_ori_deg",  "acc_ori_deg",  "jerk_ori_deg"};
        const std::string key = rng_.pick(keys);
        const std::string v =
            rng_.pick(std::vector<std::string>{"1e-308", "5e-324", "1e-12", "1e-9", "1e-6"});
        std::vector<size_t> moving;
        for (size_t i = 0; i < m->size(); ++i)
          if ((*m)[i].is_object() && (*m)[i].value("type", Json()) != "WAIT") moving.push_back(i);
        if (moving.empty() || rng_.chance(40)) {
          object_at("defaults")[key] = placeholder(v);
          desc_.push_back("speed-tiny /defaults/" + key + " -> " + v);
        } else {
          const size_t i = rng_.pick(moving);
          (*motions())[i][key] = placeholder(v);
          desc_.push_back("speed-tiny /motions/" + std::to_string(i) + "/" + key + " -> " + v);
        }
        return true;
      }
      case MutationKind::OverrideTiny: {
        if (!doc_.is_object()) return false;
        const std::string key = rng_.chance(60) ? "override_pct" : "acc_override_pct";
        const std::string v =
            rng_.pick(std::vector<std::string>{"1e-308", "5e-324", "1e-12", "1e-9", "1e-6", "1e-3", "0.01"});
        object_at("settings")[key] = placeholder(v);
        desc_.push_back("override-tiny /settings/" + key + " -> " + v);
        return true;
      }
      case MutationKind::IpoExtreme: {
        if (!doc_.is_object()) return false;
        const std::string v =
            rng_.pick(std::vector<std::string>{"5e-324", "1e-308", "1e-12", "1e-9", "1e-5", "0.0005",
                                               "0.99999", "1", "1.0000001", "10", "1e300", "-0.012"});
        object_at("settings")["ipo_cycle_s"] = placeholder(v);
        desc_.push_back("ipo-extreme /settings/ipo_cycle_s -> " + v);
        return true;
      }
      case MutationKind::StatusTurnExtreme: {
        Json* m = motions();
        if (!m) return false;
        std::vector<size_t> posed;
        for (size_t i = 0; i < m->size(); ++i)
          if ((*m)[i].is_object() && (*m)[i].contains("pose") && (*m)[i]["pose"].is_object())
            posed.push_back(i);
        if (posed.empty()) return false;
        const size_t i = rng_.pick(posed);
        const std::string key = rng_.chance(50) ? "status" : "turn";
        const std::string v = rng_.pick(
            std::vector<std::string>{"-1", "8", "63", "64", "255", "2147483647", "2147483648", "-2147483649",
                                     "4294967303", "-4294967297", "9007199254740993", "1e300", "1.5"});
        (*m)[i]["pose"][key] = placeholder(v);
        desc_.push_back("status-turn-extreme /motions/" + std::to_string(i) + "/pose/" + key + " -> " + v);
        return true;
      }
      case MutationKind::Unreachable: {
        Json* m = motions();
        if (!m) return false;
        std::vector<std::string> places;  // "i/pose", "i/via", "i/joints" (made a pose)
        for (size_t i = 0; i < m->size(); ++i) {
          const Json& x = (*m)[i];
          if (!x.is_object() || x.value("type", Json()) == "WAIT") continue;
          if (x.contains("pose") && x["pose"].is_object()) places.push_back(std::to_string(i) + "/pose");
          if (x.contains("via") && x["via"].is_object()) places.push_back(std::to_string(i) + "/via");
          if (x.contains("joints_deg")) places.push_back(std::to_string(i) + "/joints_deg");
        }
        if (places.empty()) return false;
        const std::string place = rng_.pick(places);
        const size_t i = std::stoul(place);
        const std::string xyz = rng_.pick(
            std::vector<std::string>{"[1e4, 0, 0]", "[0, 0, 1e7]", "[1e7, -1e7, 1e7]", "[-1e4, 1e4, 0.3]"});
        Json& motion = (*m)[i];
        if (place.ends_with("/joints_deg")) {
          motion.erase("joints_deg");
          motion["pose"] = Json::object({{"xyz_m", placeholder(xyz)}, {"abc_deg", Json::array({0, 90, 0})}});
          desc_.push_back("unreachable-target /motions/" + std::to_string(i) + ": joints_deg -> pose xyz_m " +
                          xyz);
        } else {
          const std::string sub = place.substr(place.find('/') + 1);
          motion[sub]["xyz_m"] = placeholder(xyz);
          desc_.push_back("unreachable-target /motions/" + std::to_string(i) + "/" + sub + "/xyz_m -> " +
                          xyz);
        }
        return true;
      }
      case MutationKind::NumberNudge: {
        auto p = pick([](const Json& j, const Pointer&) { return j.is_number(); });
        if (!p) return false;
        const double f = rng_.pick(std::vector<double>{0.5, 0.9, 0.99, 1.01, 1.1, 2});
        const Json old = doc_.at(*p);
        Json now = old.get<double>() * f;
        std::string how = " x" + format_double(f);
        if (old.get<double>() == 0) {  // x f would change nothing
          now = rng_.chance(50) ? 1 : -1;
          how = "";
        }
        desc_.push_back("number-nudge " + show(*p) + ": " + brief(old) + how + " -> " + brief(now));
        doc_.at(*p) = now;
        return true;
      }
      case MutationKind::MotionReorder: {
        Json* m = motions();
        if (!m || m->size() < 2) return false;
        const size_t i = rng_.below(m->size()), j = rng_.below(m->size());
        const uint64_t how = rng_.below(4);
        const std::string at = "/motions/" + std::to_string(i);
        if (how == 0) {
          std::swap((*m)[i], (*m)[j]);
          desc_.push_back("motion-reorder: " + at + " <-> /motions/" + std::to_string(j));
        } else if (how == 1) {
          const Json x = (*m)[i];
          m->erase(m->begin() + static_cast<std::ptrdiff_t>(i));
          m->insert(m->begin() + static_cast<std::ptrdiff_t>(std::min(j, m->size())), x);
          desc_.push_back("motion-reorder: " + at + " moved to /motions/" + std::to_string(j));
        } else if (how == 2) {
          m->erase(m->begin() + static_cast<std::ptrdiff_t>(i));
          desc_.push_back("motion-reorder: " + at + " removed");
        } else {
          const Json x = (*m)[i];
          m->insert(m->begin() + static_cast<std::ptrdiff_t>(i), x);
          desc_.push_back("motion-reorder: " + at + " doubled");
        }
        return true;
      }
      case MutationKind::TargetNudge: {
        // Arrays of plain numbers: a pose's or via's xyz_m / abc_deg, joints_deg, start.joints_deg.
        std::vector<Pointer> places;
        auto consider = [&](const Pointer& q) {
          if (!doc_.contains(q)) return;
          const Json& a = doc_.at(q);
          if (!a.is_array() || a.empty()) return;
          for (const Json& x : a)
            if (!x.is_number()) return;
          places.push_back(q);
        };
        if (Json* m = motions())
          for (size_t i = 0; i < m->size(); ++i) {
            const Pointer base = Pointer("/motions") / i;
            for (const char* sub : {"pose", "via"})
              for (const char* key : {"xyz_m", "abc_deg"}) consider(base / sub / key);
            consider(base / "joints_deg");
          }
        consider(Pointer("/start/joints_deg"));
        if (places.empty()) return false;
        const Pointer q = rng_.pick(places);
        Json& a = doc_.at(q);
        const bool metres = q.back() == "xyz_m";
        const double step = metres ? rng_.pick(std::vector<double>{0.001, 0.01, 0.05, 0.1})
                                   : rng_.pick(std::vector<double>{0.01, 1, 10, 45});
        const size_t at = rng_.below(a.size());
        const Json old = a[at];
        a[at] = old.get<double>() + (rng_.chance(50) ? step : -step);
        desc_.push_back("target-nudge " + show(q / at) + ": " + brief(old) + " -> " + brief(a[at]));
        return true;
      }
      case MutationKind::ApproxEdge: {
        const std::vector<size_t> moving = moving_motions();
        if (moving.empty()) return false;
        const size_t i = rng_.pick(moving);
        Json& motion = (*motions())[i];
        const std::string at = "/motions/" + std::to_string(i) + "/approx";
        if (motion.contains("approx") && rng_.chance(20)) {
          motion.erase("approx");
          desc_.push_back("approx-edge " + at + " removed");
          return true;
        }
        static const std::vector<std::pair<std::string, std::vector<double>>> criteria = {
            {"dis_m", {0, 1e-6, 0.001, 0.02, 0.05, 0.2, 2}},
            {"vel_pct", {0, 1, 50, 100, 150}},
            {"ori_deg", {0, 0.1, 10, 90, 180}},
            {"ptp_pct", {0, 1, 50, 100, 150}}};
        const auto& [key, values] = rng_.pick(criteria);
        const double v = rng_.pick(values);
        motion["approx"] = Json::object({{key, v}});
        desc_.push_back("approx-edge " + at + " -> {\"" + key + "\": " + format_double(v) + "}");
        return true;
      }
      case MutationKind::PlannerSwitch: {
        if (!motions()) return false;
        const bool ori = rng_.chance(50);
        const std::string key = ori ? "ori" : "planner";
        const std::string v = ori ? rng_.pick(std::vector<std::string>{"var", "constant", "joint"})
                                  : rng_.pick(std::vector<std::string>{"smooth", "ramp"});
        set_speed_key(key, v);
        return true;
      }
      case MutationKind::SpeedEdge: {
        if (!motions()) return false;
        // Plausible values and the upper edges of the documented ranges; none slows the program by more than
        // ~4x, so two or three of them stay far from the time limit (a 1 % override is valid but 100x the
        // samples: ~4 s alone in the ASan build, a flaky "hang" beside other tests). The low edges are
        // SpeedTiny's.
        static const std::vector<std::pair<std::string, std::vector<double>>> keys = {
            {"vel_cp", {0.1, 2, 10}},
            {"acc_cp", {1, 50, 1000}},
            {"jerk_cp", {10, 1000, 1e6}},
            {"vel_axis_pct", {25, 50, 100}},
            {"acc_axis_pct", {25, 50, 100}},
            {"jerk_axis_pct", {25, 100}},
            {"vel_ori_deg", {50, 1000, 3600}},
            {"acc_ori_deg", {100, 1000, 36000}},
            {"jerk_ori_deg", {1000, 1e4, 3.6e6}},
            {"override_pct", {25, 50, 100}},
            {"acc_override_pct", {25, 50, 100}}};
        const auto& [key, values] = rng_.pick(keys);
        const double v = rng_.pick(values);
        if (key == "override_pct" || key == "acc_override_pct") {
          object_at("settings")[key] = v;
          desc_.push_back("speed-edge /settings/" + key + " -> " + format_double(v));
        } else {
          set_speed_key(key, v);
        }
        return true;
      }
      case MutationKind::Truncate:
      case MutationKind::EmptyFile:
      case MutationKind::ByteFlip:
        return false;  // whole-text: apply()
    }
    return false;
  }

  Rng rng_;
  Json doc_;
  BaseKind kind_;
  std::vector<std::pair<std::string, std::string>> raw_;  // placeholder → its raw text
  std::vector<std::string> desc_;
  std::vector<MutationKind> kinds_;
  std::optional<MutationKind> text_mutation_;
  MutationKind current_ = MutationKind::NumberSpecial;  // the one being applied (for descriptions)
};

struct Weighted {
  MutationKind kind;
  unsigned weight;
};

const std::vector<Weighted>& weights(BaseKind kind) {
  using K = MutationKind;
  static const std::vector<Weighted> common = {
      {K::NumberSpecial, 14}, {K::NumberScale, 8}, {K::NumberRawToken, 5}, {K::TypeChange, 10},
      {K::KeyDelete, 8},      {K::KeyUnknown, 5},  {K::KeyDuplicate, 6},   {K::KeyControl, 4},
      {K::KeyHuge, 1},        {K::ArrayDelete, 5}, {K::ArrayDuplicate, 5}, {K::ArrayEmpty, 3},
      {K::ArrayHuge, 2},      {K::StringHuge, 2},  {K::StringControl, 4},  {K::Truncate, 3},
      {K::DeepNesting, 1},    {K::EmptyFile, 1},   {K::ByteFlip, 4},       {K::NumberNudge, 3}};
  static const std::vector<Weighted> model = [] {
    std::vector<Weighted> w = common;
    w.push_back({K::JointCount, 2});
    return w;
  }();
  static const std::vector<Weighted> program = [] {
    std::vector<Weighted> w = common;
    for (Weighted x : std::vector<Weighted>{{K::MotionFlood, 2},
                                            {K::WaitHuge, 8},
                                            {K::SpeedTiny, 10},
                                            {K::OverrideTiny, 8},
                                            {K::IpoExtreme, 8},
                                            {K::StatusTurnExtreme, 10},
                                            {K::Unreachable, 10},
                                            {K::MotionReorder, 2},
                                            {K::TargetNudge, 3},
                                            {K::ApproxEdge, 3},
                                            {K::PlannerSwitch, 2},
                                            {K::SpeedEdge, 3}})
      w.push_back(x);
    return w;
  }();
  return kind == BaseKind::Model ? model : program;
}

// The gentle kinds alone (a share of the variants, see mutate_once).
const std::vector<Weighted>& gentle_weights(BaseKind kind) {
  using K = MutationKind;
  static const std::vector<Weighted> model = {{K::NumberNudge, 1}};
  static const std::vector<Weighted> program = {{K::NumberNudge, 2},   {K::MotionReorder, 3},
                                                {K::TargetNudge, 5},   {K::ApproxEdge, 4},
                                                {K::PlannerSwitch, 3}, {K::SpeedEdge, 4}};
  return kind == BaseKind::Model ? model : program;
}

MutationKind roll(Rng& rng, const std::vector<Weighted>& w) {
  unsigned total = 0;
  for (const Weighted& x : w) total += x.weight;
  uint64_t r = rng.below(total);
  for (const Weighted& x : w) {
    if (r < x.weight) return x.kind;
    r -= x.weight;
  }
  return w.back().kind;
}

Variant mutate_once(uint64_t seed, std::string_view base, BaseKind kind) {
  Mutator m(seed, base, kind);

  Rng rng(mix_seed(seed, 0x6d757461746f72ULL));  // the choice of kinds, apart from their details
  const uint64_t r = rng.below(100);
  const int count = r < 60 ? 1 : r < 88 ? 2 : 3;
  const bool gentle = rng.chance(kind == BaseKind::Program ? 45 : 30);
  const std::vector<Weighted>& w = gentle ? gentle_weights(kind) : weights(kind);
  int done = 0;
  for (int tries = 0; done < count && tries < 20; ++tries) {
    const MutationKind k = roll(rng, w);
    if (k == MutationKind::EmptyFile && done > 0) continue;
    if (m.apply(k)) ++done;
    if (k == MutationKind::EmptyFile && done == 1) break;
  }
  return m.finish();
}

}  // namespace

Variant mutate(uint64_t seed, std::string_view base, BaseKind kind) {
  // Files stay < 2 MB: a variant that grew beyond (two huge mutations at once) is drawn again.
  for (uint64_t attempt = 0;; ++attempt) {
    Variant v = mutate_once(attempt == 0 ? seed : mix_seed(seed, attempt), base, kind);
    if (v.text.size() < kMaxVariantBytes || attempt >= 16) return v;
  }
}

Variant mutate_with(uint64_t seed, std::string_view base, BaseKind kind, MutationKind what) {
  Mutator m(seed, base, kind);
  if (!m.apply(what)) {
    Variant v = m.finish();
    v.description = std::string(mutation_kind_name(what)) + ": not applicable (base unchanged)";
    return v;
  }
  return m.finish();
}

}  // namespace rds::mutation
