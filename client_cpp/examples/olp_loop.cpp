// The OLP loop of docs/rrs-services.md over DDS: an OLP front-end opens a session on a server's Puma 560,
// sets modal motion data, sends a LIN corner with fly-by, and steps the virtual controller one IPO cycle at a
// time, answering "need more data" with the next target. Built against the installed package:
//   find_package(rds) + target_link_libraries(olp_loop rds::client)
// Usage: olp_loop SERVER [DOMAIN]    (prints the cycle time and the largest following error; exit 0 on
// success)
#include <client_cpp/client/client.hpp>

#include <cstdio>
#include <cstdlib>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: olp_loop SERVER [DOMAIN]\n");
    return 2;
  }
  const std::string server = argv[1];
  auto connected = rds::client::Client::connect({argc > 2 ? std::atoi(argv[2]) : 0, 5.0});
  if (!connected) {
    std::fprintf(stderr, "olp_loop: %s\n", connected.error().c_str());
    return 1;
  }
  rds::client::Client& client = *connected.value();
  if (!client.wait_for_server(server, 10)) {
    std::fprintf(stderr, "olp_loop: no server %s\n", server.c_str());
    return 1;
  }
  rds::client::Client::Open open;  // INITIALIZE on the server's model, ODE dynamics, 0.25 ms substeps
  open.model_name = "puma560";
  auto [initialized, session] = client.open(server, open);
  if (!session) {
    std::fprintf(stderr, "olp_loop: INITIALIZE: %s\n", initialized.text.c_str());
    return 1;
  }
  rds::client::RemoteSession& s = *session;
  const rds::VecX q_start = (rds::VecX(6) << 10, 50, -135, 15, 40, -15).finished() * rds::kDegToRad;
  auto check = [](const rds::client::Reply& r, const char* service) {
    if (static_cast<int>(r.status) >= 0) return true;
    std::fprintf(stderr, "olp_loop: %s: %s (error %d)\n", service, r.text.c_str(), r.code);
    return false;
  };
  if (!check(s.set_initial_position(q_start), "SET_INITIAL_POSITION")) return 1;
  const rds::client::Reply fk = s.forward_kinematic(q_start);  // the TCP where the robot stands
  if (!check(fk, "GET_FORWARD_KINEMATIC")) return 1;
  rds::Iso3 corner = fk.pose, end = fk.pose;  // a corner 15 cm to the side, then 10 cm up and back
  corner.translation() += rds::Vec3(0, 0.15, 0);
  end.translation() += rds::Vec3(-0.1, 0.15, 0.1);
  if (!check(s.select_motion_type(rds::MotionType::Lin), "SELECT_MOTION_TYPE") ||
      !check(s.set_value(rds_wire_SET_CARTESIAN_POSITION_SPEED, 0.2), "SET_CARTESIAN_POSITION_SPEED") ||
      !check(s.select_flyby_mode(true), "SELECT_FLYBY_MODE") ||
      !check(s.set_flyby_criterion(rds::Approx::distance(0.015)), "SET_FLYBY_CRITERION") ||
      !check(s.set_next_target(1, {std::nullopt, corner, std::nullopt, std::nullopt}), "SET_NEXT_TARGET"))
    return 1;
  bool sent_last = false, finished = false;
  double worst = 0;
  for (int cycle = 0; cycle < 10000; ++cycle) {
    const rds::client::Reply r = s.get_next_step();  // one IPO cycle
    if (!check(r, "GET_NEXT_STEP")) return 1;
    if (r.status == rds::RrsStatus::NeedMoreData) {  // fly-by: the next target, or the end
      if (!sent_last) {
        sent_last = true;
        if (!check(s.set_next_target(2, {std::nullopt, end, std::nullopt, std::nullopt}), "SET_NEXT_TARGET"))
          return 1;
      } else if (!finished) {
        finished = true;
        s.finish_program();
      }
      continue;
    }
    for (int m = 0; m < r.step.messages; ++m) {  // GET_MESSAGE while the step says messages are queued
      const rds::client::Reply msg = s.get_message();
      if (msg.message)
        std::printf("message %d: %s\n", static_cast<int>(msg.message->code), msg.message->text.c_str());
    }
    worst = std::max(worst, r.step.following_error.cwiseAbs().maxCoeff());
    if (r.status == rds::RrsStatus::FinalStep && sent_last) {
      std::printf("cycle time %.3f s, largest following error %.3g rad, %s on %s\n", r.step.elapsed_s, worst,
                  s.robot_stamp().stamp.manipulator.c_str(), server.c_str());
      return s.terminate().status == rds::RrsStatus::Ok ? 0 : 1;
    }
    if (r.status == rds::RrsStatus::FinalStep && !sent_last) {  // (exact stop at the corner)
      sent_last = true;
      s.set_next_target(2, {std::nullopt, end, std::nullopt, std::nullopt});
    }
  }
  std::fprintf(stderr, "olp_loop: no final step\n");
  return 1;
}
