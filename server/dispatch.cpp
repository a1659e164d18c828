#include "server/dispatch.hpp"

#include "sim/core/input_text.hpp"

namespace rds::server {
namespace {

RrsStatus run(Session& s, const wire::Call& c, wire::Reply& r) {
  switch (c.service) {
    case rds_wire_RESET:
      return s.reset();
    case rds_wire_TERMINATE:
      s.terminate();
      return RrsStatus::Ok;
    case rds_wire_GET_ROBOT_STAMP:
      r.stamp = s.robot_stamp();
      return RrsStatus::Ok;
    case rds_wire_GET_RCS_DATA: {
      std::string id = c.id;
      if (c.first_next == 1 || c.first_next == 2) {  // RRS's first/next walk over the parameter ids
        const std::vector<std::string> ids = s.rcs_parameter_ids();
        auto at = c.first_next == 1 ? ids.begin() : std::find(ids.begin(), ids.end(), c.id);
        if (c.first_next == 2 && at != ids.end()) ++at;
        if (at == ids.end()) {
          r.text = "GET_RCS_DATA: no parameter after " + quoted_value(c.id);
          return RrsStatus::InvalidArgument;
        }
        id = *at;
      } else if (c.first_next != 0) {
        r.text = "GET_RCS_DATA: first_next must be 0 (by id), 1 (first) or 2 (next)";
        return RrsStatus::InvalidArgument;
      }
      return s.get_rcs_data(id, r.parameter);
    }
    case rds_wire_MODIFY_RCS_DATA:
      return s.modify_rcs_data(c.id, c.contents);
    case rds_wire_GET_INVERSE_KINEMATIC: {
      const RrsStatus st = s.inverse_kinematic(c.target, c.joints, r.joints);
      if (st == RrsStatus::Ok && c.target.X_WT) r.pose = *c.target.X_WT;
      return st;
    }
    case rds_wire_GET_FORWARD_KINEMATIC:
      r.joints = c.joints;
      return s.forward_kinematic(c.joints, r.pose, r.status_bits, r.turn_bits);
    case rds_wire_SELECT_WORK_FRAMES:
      return s.select_work_frames(c.base, c.tool);
    case rds_wire_SET_INITIAL_POSITION:
      return s.set_initial_position(c.joints);
    case rds_wire_SET_NEXT_TARGET:
      return s.set_next_target(c.target_id, c.target);
    case rds_wire_SET_MOTION:
      return s.set_next_target(c.motion);
    case rds_wire_GET_NEXT_STEP:
      return s.get_next_step(r.step);
    case rds_wire_FINISH_PROGRAM:
      return s.finish_program();
    case rds_wire_SET_INTERPOLATION_TIME:
      return s.set_interpolation_time(c.value);
    case rds_wire_SELECT_MOTION_TYPE:
      return s.select_motion_type(static_cast<MotionType>(c.selection));
    case rds_wire_SELECT_TARGET_TYPE:
      return s.select_target_type(static_cast<TargetType>(c.target_type), c.target);
    case rds_wire_SELECT_PLANNER:
      return s.select_planner(static_cast<ProfileKind>(c.selection));
    case rds_wire_SET_JOINT_SPEEDS:
      return s.set_joint_speeds(c.joints);
    case rds_wire_SET_JOINT_ACCELERATIONS:
      return s.set_joint_accelerations(c.joints);
    case rds_wire_SET_JOINT_JERKS:
      return s.set_joint_jerks(c.joints);
    case rds_wire_SET_JOINT_SPEED_FRACTION:
      return s.set_joint_speed_fraction(c.value);
    case rds_wire_SET_JOINT_ACCELERATION_FRACTION:
      return s.set_joint_acceleration_fraction(c.value);
    case rds_wire_SET_CARTESIAN_POSITION_SPEED:
      return s.set_cartesian_position_speed(c.value);
    case rds_wire_SET_CARTESIAN_POSITION_ACCELERATION:
      return s.set_cartesian_position_acceleration(c.value);
    case rds_wire_SET_CARTESIAN_ORIENTATION_SPEED:
      return s.set_cartesian_orientation_speed(c.value);
    case rds_wire_SET_OVERRIDE_SPEED:
      return s.set_override_speed(c.value);
    case rds_wire_SELECT_FLYBY_MODE:
      return s.select_flyby_mode(c.selection != 0);
    case rds_wire_SET_FLYBY_CRITERIA_PARAMETER:
      return s.set_flyby_criteria_parameter(static_cast<FlybyCriterion>(c.criterion), c.value);
    case rds_wire_SELECT_FLYBY_CRITERIA:
      return s.select_flyby_criteria(static_cast<FlybyCriterion>(c.selection));
    case rds_wire_CANCEL_FLYBY_CRITERIA:
      return c.criterion == 0 ? s.cancel_flyby_criteria()
                              : s.cancel_flyby_criteria(static_cast<FlybyCriterion>(c.criterion));
    case rds_wire_SET_FLYBY_CRITERION:
      return s.set_flyby_criterion(c.approx);
    case rds_wire_SELECT_POINT_ACCURACY:
      return s.select_point_accuracy(static_cast<PointAccuracy>(c.selection));
    case rds_wire_SET_POINT_ACCURACY_PARAMETER:
      return s.set_point_accuracy_parameter(static_cast<PointAccuracy>(c.criterion), c.value);
    case rds_wire_STOP_MOTION:
      return s.stop_motion();
    case rds_wire_CONTINUE_MOTION:
      return s.continue_motion();
    case rds_wire_CANCEL_MOTION:
      return s.cancel_motion();
    case rds_wire_GET_MESSAGE:
      r.message = s.get_message();
      return RrsStatus::Ok;
    case rds_wire_SET_PAYLOAD_PARAMETER:
      return s.set_payload(c.payload);
    case rds_wire_SET_TCP_WRENCH:
      return s.set_tcp_wrench(c.wrench);
    case rds_wire_SELECT_DYNAMICS:
      return s.select_dynamics(static_cast<DynamicsBackend>(c.selection));
    case rds_wire_GET_CURRENT_TARGETID:
      r.target_id = s.current_target_id();
      return RrsStatus::Ok;
    case rds_wire_GET_HOME_JOINT_POSITION:
      r.joints = s.home_joint_position();
      return RrsStatus::Ok;
    default:
      r.text = std::string(wire::service_name(c.service)) + " is not a session service";
      return RrsStatus::BadRequest;
  }
}

}  // namespace

void execute(Session& s, const wire::Call& c, wire::Reply& reply) {
  const uint64_t queued = s.messages_queued();
  reply.status = run(s, c, reply);
  const RcsMessage* m = s.message_since(queued);  // what a failure queued; GET_MESSAGE still returns it
  if (static_cast<int>(reply.status) < 0 && reply.text.empty() && m) {
    reply.code = static_cast<int32_t>(m->code);
    reply.text = m->text;
  } else if (static_cast<int>(reply.status) < 0 && reply.code == 0) {
    reply.code = static_cast<int32_t>(RcsCode::InvalidRequest);
  }
}

bool read_only(int32_t service) {
  switch (service) {
    case rds_wire_GET_ROBOT_STAMP:
    case rds_wire_GET_RCS_DATA:
    case rds_wire_GET_FORWARD_KINEMATIC:
    case rds_wire_GET_INVERSE_KINEMATIC:
    case rds_wire_GET_CURRENT_TARGETID:
    case rds_wire_GET_HOME_JOINT_POSITION:
      return true;
    default:
      return false;
  }
}

}  // namespace rds::server
