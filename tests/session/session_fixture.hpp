#pragma once
// SessionTest: the RCS fixture's Puma 560 and motions, plus opening a session and stepping it to the end.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "sim/session/session.hpp"
#include "tests/rcs/rcs_fixture.hpp"

namespace rds::test {

class SessionTest : public test::RcsTest {
 protected:
  std::unique_ptr<Session> open(const std::string& dynamics, bool feedforward = false,
                                double substep_max = 0) {
    SessionOptions o;
    o.dynamics = *parse_dynamics_backend(dynamics);
    if (substep_max > 0) o.substep_max = substep_max;
    o.velocity_feedforward = feedforward;
    auto s = Session::initialize(m, o);
    EXPECT_TRUE(s.ok()) << s.error();
    return s.ok() ? std::move(s).value() : nullptr;
  }
  // Steps until FinalStep; returns every output.
  static std::vector<StepOutput> run(Session& s, int limit = 5000) {
    std::vector<StepOutput> outs;
    StepOutput out;
    for (int k = 0; k < limit; ++k) {
      const RrsStatus st = s.get_next_step(out);
      EXPECT_TRUE(st == RrsStatus::Ok || st == RrsStatus::FinalStep) << to_string(st);
      outs.push_back(out);
      if (st != RrsStatus::Ok) break;
    }
    return outs;
  }
};

}  // namespace rds::test
