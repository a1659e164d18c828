#include "idl/calls.hpp"

#include <array>

#include "idl/wire_convert.hpp"
#include "sim/core/input_text.hpp"

namespace rds::wire {
namespace {

constexpr std::array<EnumName<int32_t>, 53> kServiceNames = {{
    {rds_wire_INITIALIZE, "INITIALIZE"},
    {rds_wire_RESET, "RESET"},
    {rds_wire_TERMINATE, "TERMINATE"},
    {rds_wire_GET_ROBOT_STAMP, "GET_ROBOT_STAMP"},
    {rds_wire_GET_RCS_DATA, "GET_RCS_DATA"},
    {rds_wire_MODIFY_RCS_DATA, "MODIFY_RCS_DATA"},
    {rds_wire_GET_INVERSE_KINEMATIC, "GET_INVERSE_KINEMATIC"},
    {rds_wire_GET_FORWARD_KINEMATIC, "GET_FORWARD_KINEMATIC"},
    {rds_wire_SELECT_WORK_FRAMES, "SELECT_WORK_FRAMES"},
    {rds_wire_SET_INITIAL_POSITION, "SET_INITIAL_POSITION"},
    {rds_wire_SET_NEXT_TARGET, "SET_NEXT_TARGET"},
    {rds_wire_GET_NEXT_STEP, "GET_NEXT_STEP"},
    {rds_wire_SET_INTERPOLATION_TIME, "SET_INTERPOLATION_TIME"},
    {rds_wire_SELECT_MOTION_TYPE, "SELECT_MOTION_TYPE"},
    {rds_wire_SELECT_TARGET_TYPE, "SELECT_TARGET_TYPE"},
    {rds_wire_SET_JOINT_SPEEDS, "SET_JOINT_SPEEDS"},
    {rds_wire_SET_CARTESIAN_POSITION_SPEED, "SET_CARTESIAN_POSITION_SPEED"},
    {rds_wire_SET_CARTESIAN_ORIENTATION_SPEED, "SET_CARTESIAN_ORIENTATION_SPEED"},
    {rds_wire_SET_JOINT_ACCELERATIONS, "SET_JOINT_ACCELERATIONS"},
    {rds_wire_SET_CARTESIAN_POSITION_ACCELERATION, "SET_CARTESIAN_POSITION_ACCELERATION"},
    {rds_wire_SET_OVERRIDE_SPEED, "SET_OVERRIDE_SPEED"},
    {rds_wire_SELECT_FLYBY_MODE, "SELECT_FLYBY_MODE"},
    {rds_wire_SET_FLYBY_CRITERIA_PARAMETER, "SET_FLYBY_CRITERIA_PARAMETER"},
    {rds_wire_SELECT_FLYBY_CRITERIA, "SELECT_FLYBY_CRITERIA"},
    {rds_wire_CANCEL_FLYBY_CRITERIA, "CANCEL_FLYBY_CRITERIA"},
    {rds_wire_SELECT_POINT_ACCURACY, "SELECT_POINT_ACCURACY"},
    {rds_wire_SET_POINT_ACCURACY_PARAMETER, "SET_POINT_ACCURACY_PARAMETER"},
    {rds_wire_STOP_MOTION, "STOP_MOTION"},
    {rds_wire_CONTINUE_MOTION, "CONTINUE_MOTION"},
    {rds_wire_CANCEL_MOTION, "CANCEL_MOTION"},
    {rds_wire_GET_MESSAGE, "GET_MESSAGE"},
    {rds_wire_SET_PAYLOAD_PARAMETER, "SET_PAYLOAD_PARAMETER"},
    {rds_wire_SET_JOINT_JERKS, "SET_JOINT_JERKS"},
    {rds_wire_GET_CURRENT_TARGETID, "GET_CURRENT_TARGETID"},
    {rds_wire_GET_HOME_JOINT_POSITION, "GET_HOME_JOINT_POSITION"},
    {rds_wire_SET_MOTION, "SET_MOTION"},
    {rds_wire_FINISH_PROGRAM, "FINISH_PROGRAM"},
    {rds_wire_SELECT_PLANNER, "SELECT_PLANNER"},
    {rds_wire_SET_JOINT_SPEED_FRACTION, "SET_JOINT_SPEED_FRACTION"},
    {rds_wire_SET_JOINT_ACCELERATION_FRACTION, "SET_JOINT_ACCELERATION_FRACTION"},
    {rds_wire_SET_FLYBY_CRITERION, "SET_FLYBY_CRITERION"},
    {rds_wire_SELECT_DYNAMICS, "SELECT_DYNAMICS"},
    {rds_wire_SET_TCP_WRENCH, "SET_TCP_WRENCH"},
    {rds_wire_LIST_SESSIONS, "LIST_SESSIONS"},
    {rds_wire_START_STREAM, "START_STREAM"},
    {rds_wire_STOP_STREAM, "STOP_STREAM"},
    {rds_wire_JOB_SUBMIT, "JOB_SUBMIT"},
    {rds_wire_JOB_LIST, "JOB_LIST"},
    {rds_wire_JOB_STATUS, "JOB_STATUS"},
    {rds_wire_JOB_CANCEL, "JOB_CANCEL"},
    {rds_wire_JOB_DELETE, "JOB_DELETE"},
    {rds_wire_JOB_FILES, "JOB_FILES"},
    {rds_wire_JOB_READ, "JOB_READ"},
}};

// Which member of the Call union a service uses.
enum class Args {
  None,
  Initialize,
  Joints,
  Target,
  Motion,
  Selection,
  Value,
  Criterion,
  Approx,
  Kinematic,
  RcsData,
  Frames,
  Payload,
  Wrench,
  Stream,
  Job
};

Args args_of(int32_t s) {
  switch (s) {
    case rds_wire_INITIALIZE:
      return Args::Initialize;
    case rds_wire_SET_INITIAL_POSITION:
    case rds_wire_GET_HOME_JOINT_POSITION:
    case rds_wire_SET_JOINT_SPEEDS:
    case rds_wire_SET_JOINT_ACCELERATIONS:
    case rds_wire_SET_JOINT_JERKS:
      return Args::Joints;
    case rds_wire_SET_NEXT_TARGET:
    case rds_wire_SELECT_TARGET_TYPE:
      return Args::Target;
    case rds_wire_SET_MOTION:
      return Args::Motion;
    case rds_wire_SELECT_MOTION_TYPE:
    case rds_wire_SELECT_PLANNER:
    case rds_wire_SELECT_FLYBY_MODE:
    case rds_wire_SELECT_FLYBY_CRITERIA:
    case rds_wire_SELECT_POINT_ACCURACY:
    case rds_wire_SELECT_DYNAMICS:
      return Args::Selection;
    case rds_wire_SET_CARTESIAN_POSITION_SPEED:
    case rds_wire_SET_CARTESIAN_POSITION_ACCELERATION:
    case rds_wire_SET_CARTESIAN_ORIENTATION_SPEED:
    case rds_wire_SET_JOINT_SPEED_FRACTION:
    case rds_wire_SET_JOINT_ACCELERATION_FRACTION:
    case rds_wire_SET_OVERRIDE_SPEED:
    case rds_wire_SET_INTERPOLATION_TIME:
      return Args::Value;
    case rds_wire_SET_FLYBY_CRITERIA_PARAMETER:
    case rds_wire_CANCEL_FLYBY_CRITERIA:
    case rds_wire_SET_POINT_ACCURACY_PARAMETER:
      return Args::Criterion;
    case rds_wire_SET_FLYBY_CRITERION:
      return Args::Approx;
    case rds_wire_GET_INVERSE_KINEMATIC:
    case rds_wire_GET_FORWARD_KINEMATIC:
      return Args::Kinematic;
    case rds_wire_GET_RCS_DATA:
    case rds_wire_MODIFY_RCS_DATA:
      return Args::RcsData;
    case rds_wire_SELECT_WORK_FRAMES:
      return Args::Frames;
    case rds_wire_SET_PAYLOAD_PARAMETER:
      return Args::Payload;
    case rds_wire_SET_TCP_WRENCH:
      return Args::Wrench;
    case rds_wire_START_STREAM:
      return Args::Stream;
    default:
      return job_service(s) ? Args::Job : Args::None;
  }
}

}  // namespace

bool known_service(int32_t service) {
  return value_in(kServiceNames, name_in(kServiceNames, service)).has_value();
}

const char* service_name(int32_t service) {
  return name_in(kServiceNames, service).data();  // (the table's names are literals)
}

void encode(const Call& c, EncodedCall& out) {
  rds_wire_Request& w = out.sample;
  w = {};
  w.client_hi = c.client.hi, w.client_lo = c.client.lo;
  w.seq = c.seq;
  copy_text(w.server_id, c.server_id);
  w.session = c.session;
  w.call._d = c.service;
  auto& u = w.call._u;
  switch (args_of(c.service)) {
    case Args::Initialize:
      copy_text(u.init.model_name, c.model_name);
      u.init.model_json = const_cast<char*>(c.model_json.c_str());
      to_wire(c.options, u.init.options);
      break;
    case Args::Joints:
      to_wire(c.joints, u.joints);
      break;
    case Args::Target:
      u.target.target_id = c.target_id;
      u.target.target_type = c.target_type;
      to_wire(c.target, u.target.target);
      break;
    case Args::Motion:
      to_wire(c.motion, u.motion);
      break;
    case Args::Selection:
      u.selection = c.selection;
      break;
    case Args::Value:
      u.value = c.value;
      break;
    case Args::Criterion:
      u.criterion = {c.criterion, c.value};
      break;
    case Args::Approx:
      to_wire(c.approx, u.approx);
      break;
    case Args::Kinematic:
      to_wire(c.target, u.kinematic.pose);
      to_wire(c.joints, u.kinematic.q);
      break;
    case Args::RcsData:
      u.rcs_data.first_next = c.first_next;
      copy_text(u.rcs_data.id, c.id);
      copy_text(u.rcs_data.contents, c.contents);
      break;
    case Args::Frames:
      to_wire(c.base, u.frames.base);
      to_wire(c.tool, u.frames.tool);
      break;
    case Args::Payload:
      to_wire(c.payload, u.payload);
      break;
    case Args::Wrench:
      for (int k = 0; k < 6; ++k) u.wrench[k] = c.wrench[k];
      break;
    case Args::Stream:
      to_wire(c.program.q_start, u.stream.q_start);
      out.motions.assign(c.program.motions.size(), rds_wire_MotionSpec{});
      for (size_t k = 0; k < out.motions.size(); ++k) to_wire(c.program.motions[k], out.motions[k]);
      u.stream.motions._maximum = u.stream.motions._length = static_cast<uint32_t>(out.motions.size());
      u.stream.motions._buffer = out.motions.data();
      to_wire(c.setup, u.stream.setup);
      u.stream.pace = c.pace;
      break;
    case Args::Job:
      copy_text(u.job.identity, c.identity);
      u.job.job = c.job;
      u.job.spec_json = const_cast<char*>(c.spec_json.c_str());
      copy_text(u.job.name, c.job_name);
      u.job.priority = c.priority;
      u.job.all_owners = c.all_owners;
      copy_text(u.job.file, c.file);
      u.job.offset = c.offset;
      u.job.length = c.length;
      break;
    case Args::None:
      break;
  }
}

Problem decode(const rds_wire_Request& w, Call& c) {
  c.client = {w.client_hi, w.client_lo};
  c.seq = w.seq;
  c.server_id = w.server_id;
  c.session = w.session;
  c.service = w.call._d;
  if (!known_service(c.service))
    return FieldProblem{"service", "unknown service " + std::to_string(c.service)};
  const auto& u = w.call._u;
  switch (args_of(c.service)) {
    case Args::Initialize:
      c.model_name = u.init.model_name;
      c.model_json = u.init.model_json ? u.init.model_json : "";
      return from_wire(u.init.options, c.options);
    case Args::Joints:
      c.joints = from_wire(u.joints);
      return std::nullopt;
    case Args::Target:
      c.target_id = u.target.target_id;
      c.target_type = u.target.target_type;
      c.target = from_wire(u.target.target);
      return std::nullopt;
    case Args::Motion:
      return from_wire(u.motion, c.motion);
    case Args::Selection:
      c.selection = u.selection;
      return std::nullopt;
    case Args::Value:
      c.value = u.value;
      return std::nullopt;
    case Args::Criterion:
      c.criterion = u.criterion.criterion;
      c.value = u.criterion.value;
      return std::nullopt;
    case Args::Approx:
      c.approx = from_wire(u.approx);
      return std::nullopt;
    case Args::Kinematic:
      c.target = from_wire(u.kinematic.pose);
      c.joints = from_wire(u.kinematic.q);
      return std::nullopt;
    case Args::RcsData:
      c.first_next = u.rcs_data.first_next;
      c.id = u.rcs_data.id;
      c.contents = u.rcs_data.contents;
      return std::nullopt;
    case Args::Frames:
      c.base = from_wire(u.frames.base);
      c.tool = from_wire(u.frames.tool);
      return std::nullopt;
    case Args::Payload:
      c.payload = from_wire(u.payload);
      return std::nullopt;
    case Args::Wrench:
      for (int k = 0; k < 6; ++k) c.wrench[k] = u.wrench[k];
      return std::nullopt;
    case Args::Stream: {
      c.program.q_start = from_wire(u.stream.q_start);
      c.program.motions.assign(u.stream.motions._length, MotionSpec{});
      for (uint32_t k = 0; k < u.stream.motions._length; ++k)
        if (auto bad = from_wire(u.stream.motions._buffer[k], c.program.motions[k]))
          return FieldProblem{"motions/" + std::to_string(k) + "/" + bad->field, bad->what};
      c.pace = u.stream.pace;
      return from_wire(u.stream.setup, c.setup);
    }
    case Args::Job:
      c.identity = u.job.identity;
      c.job = u.job.job;
      c.spec_json = u.job.spec_json ? u.job.spec_json : "";
      c.job_name = u.job.name;
      c.priority = u.job.priority;
      c.all_owners = u.job.all_owners;
      c.file = u.job.file;
      c.offset = u.job.offset;
      c.length = u.job.length;
      // Both are shown in listings, logs and a job's results and report (JSON, which takes only UTF-8).
      if (!one_line_text(c.identity))
        return FieldProblem{"identity", quoted_value(c.identity) + " is not one line of UTF-8 text"};
      if (!one_line_text(c.job_name))
        return FieldProblem{"name", quoted_value(c.job_name) + " is not one line of UTF-8 text"};
      return std::nullopt;
    case Args::None:
      return std::nullopt;
  }
  return std::nullopt;
}

void encode(const Reply& r, EncodedReply& out) {
  rds_wire_Reply& w = out.sample;
  w = {};
  w.client_hi = r.client.hi, w.client_lo = r.client.lo;
  w.seq = r.seq;
  w.session = r.session;
  w.status = static_cast<int32_t>(r.status);
  w.code = r.code;
  copy_text(w.text, r.text);
  w.result._d = r.service;
  auto& u = w.result._u;
  switch (r.service) {
    case rds_wire_INITIALIZE:
      u.init.rrs_version = r.rrs_version;
      u.init.axes = r.axes;
      copy_text(u.init.robot, r.robot);
      break;
    case rds_wire_GET_NEXT_STEP:
      to_wire(r.step, u.step);
      break;
    case rds_wire_GET_MESSAGE:
      if (r.message)
        to_wire(*r.message, u.message);
      else
        u.message.severity = -1;
      break;
    case rds_wire_GET_ROBOT_STAMP:
      copy_text(u.stamp.manipulator, r.stamp.manipulator);
      copy_text(u.stamp.controller, r.stamp.controller);
      copy_text(u.stamp.software, r.stamp.software);
      break;
    case rds_wire_GET_FORWARD_KINEMATIC:
    case rds_wire_GET_INVERSE_KINEMATIC:
      to_wire(r.pose, u.kinematics.pose);
      u.kinematics.status = r.status_bits;
      u.kinematics.turn = r.turn_bits;
      to_wire(r.joints, u.kinematics.q);
      break;
    case rds_wire_GET_HOME_JOINT_POSITION:
      to_wire(r.joints, u.joints);
      break;
    case rds_wire_GET_CURRENT_TARGETID:
      u.target_id = r.target_id;
      break;
    case rds_wire_GET_RCS_DATA:
      copy_text(u.rcs_data.id, r.parameter.id);
      copy_text(u.rcs_data.contents, r.parameter.contents);
      u.rcs_data.writable = r.parameter.writable;
      break;
    case rds_wire_LIST_SESSIONS:
      out.sessions.assign(r.sessions.size(), rds_wire_SessionInfo{});
      for (size_t k = 0; k < r.sessions.size(); ++k) {
        const SessionInfo& s = r.sessions[k];
        rds_wire_SessionInfo& i = out.sessions[k];
        i.session = s.session;
        i.owner_hi = s.owner.hi, i.owner_lo = s.owner.lo;
        copy_text(i.robot, s.robot);
        i.mode = s.mode;
        i.elapsed_s = s.elapsed_s;
        i.steps = s.steps;
        i.missed = s.missed;
      }
      u.sessions._maximum = u.sessions._length = static_cast<uint32_t>(out.sessions.size());
      u.sessions._buffer = out.sessions.data();
      break;
    case rds_wire_JOB_SUBMIT:
    case rds_wire_JOB_STATUS:
    case rds_wire_JOB_CANCEL:
      if (!r.jobs.empty()) to_wire(r.jobs.front(), r.server_id, u.job);
      break;
    case rds_wire_JOB_LIST:
      out.jobs.assign(r.jobs.size(), rds_wire_JobStatus{});
      for (size_t k = 0; k < r.jobs.size(); ++k) to_wire(r.jobs[k], r.server_id, out.jobs[k]);
      u.jobs._maximum = u.jobs._length = static_cast<uint32_t>(out.jobs.size());
      u.jobs._buffer = out.jobs.data();
      break;
    case rds_wire_JOB_FILES:
      out.files.assign(r.files.size(), rds_wire_JobFile{});
      for (size_t k = 0; k < r.files.size(); ++k) {
        copy_text(out.files[k].name, r.files[k].name);
        out.files[k].size = r.files[k].size;
        out.files[k].condition = r.files[k].condition;
      }
      u.files._maximum = u.files._length = static_cast<uint32_t>(out.files.size());
      u.files._buffer = out.files.data();
      break;
    case rds_wire_JOB_READ:
      u.chunk.total = r.chunk.total;
      u.chunk.offset = r.chunk_offset;
      u.chunk.data._maximum = u.chunk.data._length = static_cast<uint32_t>(r.chunk.data.size());
      u.chunk.data._buffer = reinterpret_cast<uint8_t*>(const_cast<char*>(r.chunk.data.data()));
      break;
    default:
      break;
  }
}

bool job_service(int32_t service) {
  return service >= rds_wire_JOB_SUBMIT && service <= rds_wire_JOB_READ;
}

void to_wire(const jobs::JobInfo& j, const std::string& server_id, rds_wire_JobStatus& w) {
  copy_text(w.server_id, server_id);
  w.job = j.id;
  copy_text(w.owner, j.owner);
  copy_text(w.name, j.name);
  w.priority = j.priority;
  w.state = static_cast<int32_t>(j.state);
  w.submitted = j.submitted, w.started = j.started, w.finished = j.finished;
  w.attempts = j.attempts;
  w.conditions_done = j.conditions_done, w.conditions_total = j.conditions_total;
  copy_text(w.error, j.error);
}

jobs::JobInfo from_wire(const rds_wire_JobStatus& w) {
  jobs::JobInfo j;
  j.id = w.job;
  j.owner = w.owner;
  j.name = w.name;
  j.priority = w.priority;
  j.state = w.state >= 0 && w.state <= 4 ? static_cast<jobs::JobState>(w.state) : jobs::JobState::Failed;
  j.submitted = w.submitted, j.started = w.started, j.finished = w.finished;
  j.attempts = w.attempts;
  j.conditions_done = w.conditions_done, j.conditions_total = w.conditions_total;
  j.error = w.error;
  return j;
}

Reply decode(const rds_wire_Reply& w) {
  Reply r;
  r.client = {w.client_hi, w.client_lo};
  r.seq = w.seq;
  r.session = w.session;
  r.service = w.result._d;
  r.status = static_cast<RrsStatus>(w.status);
  r.code = w.code;
  r.text = w.text;
  const auto& u = w.result._u;
  switch (r.service) {
    case rds_wire_INITIALIZE:
      r.rrs_version = u.init.rrs_version;
      r.axes = u.init.axes;
      r.robot = u.init.robot;
      break;
    case rds_wire_GET_NEXT_STEP:
      r.step = from_wire(u.step);
      break;
    case rds_wire_GET_MESSAGE:
      if (u.message.severity >= 0) r.message = from_wire(u.message);
      break;
    case rds_wire_GET_ROBOT_STAMP:
      r.stamp = {u.stamp.manipulator, u.stamp.controller, u.stamp.software};
      break;
    case rds_wire_GET_FORWARD_KINEMATIC:
    case rds_wire_GET_INVERSE_KINEMATIC:
      r.pose = from_wire(u.kinematics.pose);
      r.status_bits = u.kinematics.status;
      r.turn_bits = u.kinematics.turn;
      r.joints = from_wire(u.kinematics.q);
      break;
    case rds_wire_GET_HOME_JOINT_POSITION:
      r.joints = from_wire(u.joints);
      break;
    case rds_wire_GET_CURRENT_TARGETID:
      r.target_id = u.target_id;
      break;
    case rds_wire_GET_RCS_DATA:
      r.parameter = {u.rcs_data.id, u.rcs_data.contents, u.rcs_data.writable};
      break;
    case rds_wire_LIST_SESSIONS:
      for (uint32_t k = 0; k < u.sessions._length; ++k) {
        const rds_wire_SessionInfo& i = u.sessions._buffer[k];
        r.sessions.push_back(
            {i.session, {i.owner_hi, i.owner_lo}, i.robot, i.mode, i.elapsed_s, i.steps, i.missed});
      }
      break;
    case rds_wire_JOB_SUBMIT:
    case rds_wire_JOB_STATUS:
    case rds_wire_JOB_CANCEL:
      r.server_id = u.job.server_id;
      r.jobs.push_back(from_wire(u.job));
      break;
    case rds_wire_JOB_LIST:
      for (uint32_t k = 0; k < u.jobs._length; ++k) r.jobs.push_back(from_wire(u.jobs._buffer[k]));
      break;
    case rds_wire_JOB_FILES:
      for (uint32_t k = 0; k < u.files._length; ++k)
        r.files.push_back({u.files._buffer[k].name, u.files._buffer[k].size, u.files._buffer[k].condition});
      break;
    case rds_wire_JOB_READ:
      r.chunk.total = u.chunk.total;
      r.chunk_offset = u.chunk.offset;
      r.chunk.data.assign(reinterpret_cast<const char*>(u.chunk.data._buffer), u.chunk.data._length);
      break;
    default:
      break;
  }
  return r;
}

}  // namespace rds::wire
