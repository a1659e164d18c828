#pragma once
// One random-chain case and what the checks know of each motion (random_chain_checks.hpp).
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "sim/kinematics/jacobian.hpp"
#include "sim/rcs/interpolator.hpp"
#include "tests/rcs/random_programs.hpp"

namespace rds::test::random_chains {

using Json = nlohmann::json;

struct Case {
  int index = 0;
  uint32_t seed = 0;
  Json json;
  Program program;
  PlanResult r;
  std::vector<std::pair<std::string, std::string>> fails;  // check, what (the first 12)
  std::set<std::string> failed;                            // every check that failed
  void fail(const std::string& check, const std::string& what) {
    failed.insert(check);
    if (fails.size() < 12) fails.emplace_back(check, what);
  }
};

struct Info {
  const MotionSpec* spec = nullptr;
  bool cart = false, joint_ori = false, chain = false;
  Path path;                  // LIN/CIRC
  Vec3 corner;                // programmed end position
  Mat3 R_end;                 // and orientation
  VecX q_start, q_end;        // joints at its start and end
  int first = -1, last = -1;  // its samples (by label)
};

// The TCP's path speed at a sample, from q̇ [m/s].
inline double path_speed(const RobotModel& model, const IpoSample& s) {
  return (geometric_jacobian(model, s.q).topRows<3>() * s.qd).norm();
}

}  // namespace rds::test::random_chains
