#include "jobs/iso_spec.hpp"

#include <filesystem>

#include "sim/core/input_text.hpp"
#include "sim/core/pose.hpp"
#include "sim/model/json_reader.hpp"
#include "sim/model/load_model.hpp"
#include "sim/rcs/messages.hpp"
#include "sim/session/timing.hpp"

namespace rds::iso {

std::string Condition::label() const {
  return format_text("v%g l%g ", speed * 100, load * 100) + std::string(to_string(planner)) + " " +
         std::string(to_string(flyby)) + " " + std::string(to_string(dynamics));
}

std::vector<Condition> Spec::grid() const {
  std::vector<Condition> g;
  for (double v : speeds)
    for (double l : loads)
      for (ProfileKind p : planners)
        for (MotionParams::Flyby f : flybys)
          for (DynamicsBackend d : dynamics) g.push_back({v, l, p, f, d});
  return g;
}

namespace {

constexpr std::string_view kFormat = "rds-iso9283/1";
constexpr size_t kMaxSpecBytes = size_t{1} << 20;
constexpr double kMaxRuns = 5000;  // one spec's work is bounded (the default grid is 24 runs per test)

double in_range(const JsonNode& n, double lo, double hi, const char* unit, bool open_lo = false) {
  const double x = n.number();
  if (x < lo || x > hi || (open_lo && x == lo))
    n.fail(format_text(open_lo ? "must be in (%g, %g] " : "must be in [%g, %g] ", lo, hi) + unit + " (got " +
           n.shown() + ")");
  return x;
}

// A non-empty list of distinct entries, each read by `read`.
template <class T, class F>
std::vector<T> list_of(const JsonNode& n, F read) {
  if (n.size() == 0) n.fail("must not be empty");
  if (n.size() > 20) n.fail("at most 20 entries");
  std::vector<T> out;
  for (size_t i = 0; i < n.size(); ++i) {
    const T v = read(n.at(i));
    if (std::find(out.begin(), out.end(), v) != out.end()) n.at(i).fail("given twice");
    out.push_back(v);
  }
  return out;
}

template <class E, size_t N>
E name_of(const JsonNode& n, const std::array<EnumName<E>, N>& table) {
  const std::optional<E> v = value_in(table, n.string());
  if (!v) n.fail("must be " + choices_in(table) + " (got " + n.shown() + ")");
  return *v;
}

void read_cube(const JsonNode& n, CubeSearch& c) {
  n.only_keys({"centre_m", "side_m", "abc_deg"});
  if (auto x = n.find("centre_m")) c.centre = x->vec3();
  if (auto x = n.find("side_m")) c.side = in_range(*x, 0, 10, "m", true);
  if (auto x = n.find("abc_deg")) c.abc_deg = x->vec3();
}

Payload read_load(const JsonNode& n) {
  n.only_keys({"mass_kg", "com_m", "inertia_kgm2"});
  Payload p;
  p.mass = in_range(n.at("mass_kg"), 0, 1e4, "kg");
  if (auto x = n.find("com_m")) p.com = x->vec3();
  if (auto x = n.find("inertia_kgm2")) p.inertia = read_inertia(*x);
  if (auto bad = validate_payload(p)) n.fail(*bad);
  return p;
}

// The tool: its TCP in the flange frame (replacing the model's) and its rated load.
void read_tool(const JsonNode& n, Spec& s) {
  n.only_keys({"xyz_m", "abc_deg", "load"});
  if (n.has("xyz_m") || n.has("abc_deg")) {
    const Vec3 xyz = n.has("xyz_m") ? n.at("xyz_m").vec3() : Vec3::Zero();
    if (xyz.norm() > 10) n.at("xyz_m").fail("the TCP must lie within 10 m of the flange");
    auto m = std::make_shared<RobotModel>(*s.model);
    m->tool = pose_from_xyz_abc_deg(xyz, n.has("abc_deg") ? n.at("abc_deg").vec3() : Vec3::Zero());
    s.model = m;
  }
  if (auto x = n.find("load")) s.rated_load = read_load(*x);
}

void read_rated(const JsonNode& n, MotionParams& m) {
  n.only_keys({"vel_cp", "acc_cp", "jerk_cp"});
  m.vel_cp = in_range(n.at("vel_cp"), 0, 10, "m/s", true);
  if (auto x = n.find("acc_cp")) m.acc_cp = in_range(*x, 0, 1000, "m/s²", true);
  if (auto x = n.find("jerk_cp")) m.jerk_cp = in_range(*x, 0, 1e6, "m/s³", true);
}

double percent(const JsonNode& n) {
  return in_range(n, 0, 100, "%", true) / 100;
}

void read_conditions(const JsonNode& n, Spec& s) {
  n.only_keys({"speed_pct", "load_pct", "planner", "flyby", "dis_m", "vel_pct", "dynamics", "cycles"});
  if (auto x = n.find("speed_pct")) s.speeds = list_of<double>(*x, percent);
  if (auto x = n.find("load_pct")) s.loads = list_of<double>(*x, percent);
  if (auto x = n.find("planner"))
    s.planners = list_of<ProfileKind>(*x, [](const JsonNode& e) { return name_of(e, kProfileKindNames); });
  if (auto x = n.find("flyby"))
    s.flybys = list_of<MotionParams::Flyby>(*x, [](const JsonNode& e) { return name_of(e, kFlybyNames); });
  if (auto x = n.find("dynamics"))
    s.dynamics =
        list_of<DynamicsBackend>(*x, [](const JsonNode& e) { return name_of(e, kDynamicsBackendNames); });
  if (auto x = n.find("dis_m")) s.rated.dis_m = in_range(*x, 0, 10, "m", true);
  if (auto x = n.find("vel_pct")) s.rated.vel_fraction = percent(*x);
  if (auto x = n.find("cycles")) s.cycles = static_cast<int>(x->integer(1, 100));
}

void read_measurement(const JsonNode& n, Spec& s) {
  n.only_keys({"band_mm", "dwell_s", "settle_s", "substep_s", "trace"});
  if (auto x = n.find("band_mm")) s.band_m = in_range(*x, 0, 100, "mm", true) / 1000;
  if (auto x = n.find("dwell_s")) s.rated.dwell_s = in_range(*x, 0.1, 60, "s");
  if (auto x = n.find("settle_s")) s.settle_s = in_range(*x, 0.1, 60, "s");
  if (auto x = n.find("substep_s")) s.substep_s = in_range(*x, SubstepBounds::min, SubstepBounds::max, "s");
  if (auto x = n.find("trace")) {
    const std::string t = x->string();
    if (t != "position_loop" && t != "ipo")
      x->fail("must be \"position_loop\" or \"ipo\" (got " + x->shown() + ")");
    s.trace_fine = t == "position_loop";
  }
}

void read_variation(const JsonNode& n, Variation& v) {
  n.only_keys({"seed", "friction_pct", "payload_pct", "noise_mm", "start_scatter_deg"});
  if (auto x = n.find("seed")) v.seed = static_cast<uint32_t>(x->integer(0, 4294967295LL));
  if (auto x = n.find("friction_pct")) v.friction = in_range(*x, 0, 50, "%") / 100;
  if (auto x = n.find("payload_pct")) v.payload = in_range(*x, 0, 50, "%") / 100;
  if (auto x = n.find("noise_mm")) v.noise_m = in_range(*x, 0, 10, "mm") / 1000;
  if (auto x = n.find("start_scatter_deg")) v.start_scatter_rad = in_range(*x, 0, 5, "deg") * kDegToRad;
}

// "model": the model document itself, or a file (relative to `dir`), or on a server a model name of its
// models directory (`dir`).
void read_model(const JsonNode& model, const std::string& dir, ModelRefs refs, Spec& s) {
  Expected<RobotModelPtr> loaded = Error{""};
  if (model.raw().is_object()) {
    s.model_file = "inline";  // (the model document was in the spec)
    loaded = load_model_json(model.raw().dump(), "the model document");
  } else if (refs == ModelRefs::Names) {
    const std::string name = model.string();
    if (!plain_file_name(name))
      model.fail(std::string("a model name of the server's models directory (letters, digits, '-', '_', "
                             "'.'; no path), or the model document itself (got ")
                     .append(model.shown())
                     .append(")"));
    s.model_file = (std::filesystem::path(dir) / (name.ends_with(".json") ? name : name + ".json")).string();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(s.model_file, ec))
      model.fail("no model \"" + name + "\" on this server (give the model document itself instead)");
    loaded = load_model_file(s.model_file);
  } else {
    const std::filesystem::path mp(model.string());
    s.model_file = mp.is_absolute() || dir.empty() ? mp.string() : (std::filesystem::path(dir) / mp).string();
    loaded = load_model_file(s.model_file);
  }
  if (!loaded) model.fail(loaded.error());
  s.model = *loaded;
}

Spec read_spec(const JsonNode& root, const std::string& dir, ModelRefs refs) {
  root.only_keys({"format", "name", "model", "cube", "tool", "rated", "tests", "conditions", "measurement",
                  "variation"});
  if (root.at("format").string() != kFormat)
    root.at("format").fail("must be \"" + std::string(kFormat) + "\" (got " + root.at("format").shown() +
                           ")");
  Spec s;
  if (auto x = root.find("name")) s.name = x->string();
  read_model(root.at("model"), dir, refs, s);
  if (auto x = root.find("tool")) read_tool(*x, s);
  if (auto x = root.find("cube")) read_cube(*x, s.cube);
  read_rated(root.at("rated"), s.rated);
  s.tests = list_of<std::string>(root.at("tests"), [](const JsonNode& e) {
    const std::string t = e.string();
    if (std::find(kTestNames.begin(), kTestNames.end(), t) == kTestNames.end()) {
      std::string names;
      for (const char* n : kTestNames) names += std::string(names.empty() ? "" : ", ") + n;
      e.fail("unknown test " + e.shown() + " (one of " + names + ")");
    }
    return t;
  });
  if (auto x = root.find("conditions")) read_conditions(*x, s);
  if (auto x = root.find("measurement")) read_measurement(*x, s);
  if (auto x = root.find("variation")) read_variation(*x, s.variation);
  const double runs = static_cast<double>(s.tests.size() * s.speeds.size() * s.loads.size() *
                                          s.planners.size() * s.flybys.size() * s.dynamics.size()) *
                      s.cycles;
  if (runs > kMaxRuns)
    root.fail(
        format_text("the grid has %.0f runs (tests × speeds × loads × planners × fly-bys × dynamics × "
                    "cycles), more than %g",
                    runs, kMaxRuns));
  if (s.cycles > 1 && !s.variation.on())
    root.at("conditions")
        .at("cycles")
        .fail(
            "more than one cycle without variation repeats the same run exactly (set variation, or cycles "
            "1)");
  return s;
}

}  // namespace

Expected<Spec> parse_spec(std::string_view text, const std::string& origin, const std::string& dir,
                          ModelRefs refs) {
  try {
    const nlohmann::json j = parse_json_text(text, origin);
    Spec s = read_spec(JsonNode(j, ""), dir, refs);
    s.file = origin;
    return s;
  } catch (const JsonError& e) {
    return Error{located_message(origin, e)};
  } catch (const std::runtime_error& e) {
    return Error{e.what()};
  }
}

Expected<Spec> load_spec(const std::string& path) {
  auto text = read_text_file(path, kMaxSpecBytes, "test spec");
  if (!text) return Error{text.error()};
  return parse_spec(*text, path, std::filesystem::path(path).parent_path().string());
}

Expected<std::string> self_contained_spec(const std::string& path) {
  auto text = read_text_file(path, kMaxSpecBytes, "test spec");
  if (!text) return Error{text.error()};
  try {
    nlohmann::json j = parse_json_text(*text, path);
    if (!j.is_object() || !j.contains("model") || !j["model"].is_string()) return *text;
    const std::filesystem::path mp(j["model"].get<std::string>());
    const std::string file =
        mp.is_absolute() ? mp.string() : (std::filesystem::path(path).parent_path() / mp).string();
    auto model = read_text_file(file, kMaxSpecBytes, "model file");
    if (!model) return Error{path + ": /model: " + model.error()};
    j["model"] = parse_json_text(*model, file);
    return j.dump();
  } catch (const JsonError& e) {
    return Error{located_message(path, e)};
  } catch (const std::runtime_error& e) {
    return Error{e.what()};
  }
}

}  // namespace rds::iso
