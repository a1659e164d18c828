#pragma once
// An ISO 9283 test spec ("rds-iso9283/1", docs/iso9283.md): the model, the tool (TCP and rated load), the
// cube, the tests, and the grid of conditions they run under, with the measurement's settings and the seeded
// variation between cycles. Every problem is "<file>: <json pointer>: <what>".
#include <cstdint>
#include <string>
#include <vector>

#include "jobs/iso_paths.hpp"
#include "sim/dynamics/backend.hpp"
#include "sim/dynamics/dynamics_data.hpp"

namespace rds::iso {

// What differs between cycles, drawn from `seed` (a deterministic simulation repeats itself exactly: without
// variation RP = RT = 0 by construction).
struct Variation {
  uint32_t seed = 1;
  double friction = 0;           // each axis's viscous and Coulomb friction × (1 + U(−f, f))
  double payload = 0;            // the load's mass and inertia × (1 + U(−p, p))
  double noise_m = 0;            // σ of the measured TCP position per axis [m] (a laser tracker's noise)
  double start_scatter_rad = 0;  // each axis's start position + U(−s, s) [rad]
  bool on() const { return friction > 0 || payload > 0 || noise_m > 0 || start_scatter_rad > 0; }
};

// One point of the grid.
struct Condition {
  double speed = 1;  // fraction of the rated speed
  double load = 1;   // fraction of the rated load
  ProfileKind planner = ProfileKind::Smooth;
  MotionParams::Flyby flyby = MotionParams::Flyby::Exact;
  DynamicsBackend dynamics = DynamicsBackend::Ode;
  std::string label() const;  // "v100 l100 smooth exact ode"
};

struct Spec {
  std::string file;  // where it was read from
  std::string name;
  std::string model_file;  // as resolved (relative to the spec's folder)
  RobotModelPtr model;     // with the spec's TCP (tool.xyz_m / abc_deg) when it gives one
  CubeSearch cube;
  Payload rated_load;  // 100 % (mass 0: none)
  MotionParams rated;  // vel_cp / acc_cp / jerk_cp at 100 %, C_DIS, C_VEL, dwell, look-ahead
  std::vector<std::string> tests;
  std::vector<double> speeds = {1.0, 0.5, 0.1}, loads = {1.0, 0.1};
  std::vector<ProfileKind> planners = {ProfileKind::Smooth, ProfileKind::Ramp};
  std::vector<MotionParams::Flyby> flybys = {MotionParams::Flyby::Exact, MotionParams::Flyby::Distance};
  std::vector<DynamicsBackend> dynamics = {DynamicsBackend::Ode};
  int cycles = 1;
  double band_m = 5e-5;   // stabilisation band [m]
  double settle_s = 1.0;  // [s] watched after the last target
  double substep_s = 2.5e-4;
  bool trace_fine = true;  // metrics at the position-loop rate (else at the IPO cycle)
  Variation variation;
  std::vector<Condition> grid() const;  // speeds × loads × planners × fly-bys × dynamics, in that order
};

Expected<Spec> load_spec(const std::string& path);
// What a "model" string names: a file (relative to the spec's folder), or on a server, where no client may
// name a path, a model of its models directory. The model document itself (a JSON object) is read either way.
enum class ModelRefs { Files, Names };
// `dir`: the folder a model reference is resolved in.
Expected<Spec> parse_spec(std::string_view text, const std::string& origin, const std::string& dir,
                          ModelRefs refs = ModelRefs::Files);
// The spec file's text with its model file's document in place of the reference (what `rds job submit`
// sends: the job holds everything it runs with).
Expected<std::string> self_contained_spec(const std::string& path);

}  // namespace rds::iso
