#include "client_cpp/client/client.hpp"

namespace rds::client {

RemoteSession::~RemoteSession() {
  if (!terminated_) terminate();
}

Call RemoteSession::make(int32_t service) const {
  Call c;
  c.service = service;
  c.session = session_;
  return c;
}

Reply RemoteSession::call(Call c, double timeout_s) {
  c.session = session_;
  return client_.call(server_, std::move(c), timeout_s);
}

Reply RemoteSession::set_initial_position(const VecX& q) {
  Call c = make(rds_wire_SET_INITIAL_POSITION);
  c.joints = q;
  return call(std::move(c));
}

Reply RemoteSession::set_next_target(const MotionSpec& motion) {
  Call c = make(rds_wire_SET_MOTION);
  c.motion = motion;
  return call(std::move(c));
}

Reply RemoteSession::set_next_target(int target_id, const Target& target) {
  Call c = make(rds_wire_SET_NEXT_TARGET);
  c.target_id = target_id;
  c.target = target;
  return call(std::move(c));
}

Reply RemoteSession::select_motion_type(MotionType type) {
  Call c = make(rds_wire_SELECT_MOTION_TYPE);
  c.selection = static_cast<int32_t>(type);
  return call(std::move(c));
}

Reply RemoteSession::select_planner(ProfileKind planner) {
  Call c = make(rds_wire_SELECT_PLANNER);
  c.selection = static_cast<int32_t>(planner);
  return call(std::move(c));
}

Reply RemoteSession::select_target_type(TargetType type, const Target& position) {
  Call c = make(rds_wire_SELECT_TARGET_TYPE);
  c.target_type = static_cast<int32_t>(type);
  c.target = position;
  return call(std::move(c));
}

Reply RemoteSession::set_value(int32_t service, double value) {
  Call c = make(service);
  c.value = value;
  return call(std::move(c));
}

Reply RemoteSession::set_joint_values(int32_t service, const VecX& values) {
  Call c = make(service);
  c.joints = values;
  return call(std::move(c));
}

Reply RemoteSession::select_flyby_mode(bool on) {
  Call c = make(rds_wire_SELECT_FLYBY_MODE);
  c.selection = on ? 1 : 0;
  return call(std::move(c));
}

Reply RemoteSession::set_flyby_criterion(const Approx& criterion) {
  Call c = make(rds_wire_SET_FLYBY_CRITERION);
  c.approx = criterion;
  return call(std::move(c));
}

Reply RemoteSession::select_point_accuracy(PointAccuracy accuracy) {
  Call c = make(rds_wire_SELECT_POINT_ACCURACY);
  c.selection = static_cast<int32_t>(accuracy);
  return call(std::move(c));
}

Reply RemoteSession::get_next_step() {
  return call(make(rds_wire_GET_NEXT_STEP));
}

std::future<Reply> RemoteSession::get_next_step_async() {
  return client_.call_async(server_, make(rds_wire_GET_NEXT_STEP));
}

Reply RemoteSession::finish_program() {
  return call(make(rds_wire_FINISH_PROGRAM));
}

Reply RemoteSession::get_message() {
  return call(make(rds_wire_GET_MESSAGE));
}

Reply RemoteSession::set_payload(const Payload& payload) {
  Call c = make(rds_wire_SET_PAYLOAD_PARAMETER);
  c.payload = payload;
  return call(std::move(c));
}

Reply RemoteSession::get_rcs_data(const std::string& id, int first_next) {
  Call c = make(rds_wire_GET_RCS_DATA);
  c.id = id;
  c.first_next = first_next;
  return call(std::move(c));
}

Reply RemoteSession::modify_rcs_data(const std::string& id, const std::string& contents) {
  Call c = make(rds_wire_MODIFY_RCS_DATA);
  c.id = id;
  c.contents = contents;
  return call(std::move(c));
}

Reply RemoteSession::forward_kinematic(const VecX& q) {
  Call c = make(rds_wire_GET_FORWARD_KINEMATIC);
  c.joints = q;
  return call(std::move(c));
}

Reply RemoteSession::inverse_kinematic(const Target& pose, const VecX& seed) {
  Call c = make(rds_wire_GET_INVERSE_KINEMATIC);
  c.target = pose;
  c.joints = seed;
  return call(std::move(c));
}

Reply RemoteSession::robot_stamp() {
  return call(make(rds_wire_GET_ROBOT_STAMP));
}

Reply RemoteSession::start_stream(const Program& program, const RunSetup& setup, double pace) {
  Call c = make(rds_wire_START_STREAM);
  c.program = program;
  c.setup = setup;
  c.pace = pace;
  return call(std::move(c));
}

Reply RemoteSession::stop_stream() {
  return call(make(rds_wire_STOP_STREAM));
}

Reply RemoteSession::reset() {
  return call(make(rds_wire_RESET));
}

Reply RemoteSession::terminate() {
  terminated_ = true;
  return call(make(rds_wire_TERMINATE));
}

RrsStatus RemotePort::keep(const Reply& r) {
  // A session's own failure queued a message (the runner fetches it); the server's or the client's do not.
  failure_ = static_cast<int>(r.status) <= -100 ? r.text : "";
  return r.status;
}

RrsStatus RemotePort::get_next_step(StepOutput& out) {
  Reply r = s_.get_next_step();
  if (static_cast<int>(r.status) >= 0) out = std::move(r.step);
  return keep(r);
}

std::optional<RcsMessage> RemotePort::get_message() {
  Reply r = s_.get_message();
  keep(r);
  return static_cast<int>(r.status) >= 0 ? r.message : std::nullopt;
}

}  // namespace rds::client
