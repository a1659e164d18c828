#pragma once
// One service call and its reply as C++ values, and their wire form (idl/rds.idl Request / Reply): what the
// client library encodes and the server decodes, and back. A service reads only the fields it takes.
#include <optional>
#include <string>
#include <vector>

#include "idl/dds_raii.hpp"
#include "idl/rds.h"
#include "jobs/job_store.hpp"
#include "sim/session/program_runner.hpp"
#include "sim/session/session.hpp"

namespace rds::wire {

struct Call {
  dds::Guid client;
  int64_t seq = 0;
  std::string server_id;
  uint64_t session = 0;
  int32_t service = 0;  // rds_wire_INITIALIZE, ...
  // INITIALIZE
  std::string model_name, model_json;
  SessionOptions options;
  // joint vectors: SET_INITIAL_POSITION, SET_JOINT_SPEEDS/ACCELERATIONS/JERKS, GET_FORWARD_KINEMATIC, the
  // seed of GET_INVERSE_KINEMATIC
  VecX joints;
  Target target;  // SET_NEXT_TARGET, SELECT_TARGET_TYPE, GET_INVERSE_KINEMATIC's pose
  int32_t target_id = 0, target_type = 0;
  MotionSpec motion;      // SET_MOTION
  int32_t selection = 0;  // the SELECT_* services
  double value = 0;       // the one-number setters; SET_*_CRITERIA/ACCURACY_PARAMETER's value
  int32_t criterion = 0;  // SET_FLYBY_CRITERIA_PARAMETER, CANCEL_FLYBY_CRITERIA, SET_POINT_ACCURACY_PARAMETER
  Approx approx;          // SET_FLYBY_CRITERION
  int32_t first_next = 0;  // GET_RCS_DATA
  std::string id, contents;
  Iso3 base = Iso3::Identity(), tool = Iso3::Identity();  // SELECT_WORK_FRAMES
  Payload payload;                                        // SET_PAYLOAD_PARAMETER
  Vec6 wrench = Vec6::Zero();                             // SET_TCP_WRENCH
  Program program;  // START_STREAM: q_start and motions (the settings are the session's)
  RunSetup setup;
  double pace = 0;
  // the job services (JOB_*)
  std::string identity, spec_json, job_name, file;
  int64_t job = 0, offset = 0;
  int32_t priority = 0, length = 0;
  bool all_owners = false;
};

struct SessionInfo {
  uint64_t session = 0;
  dds::Guid owner;
  std::string robot;
  int32_t mode = 0;  // 0 on demand, 1 streaming, 2 failed, 3 stream done
  double elapsed_s = 0;
  uint64_t steps = 0, missed = 0;
};

struct Reply {
  dds::Guid client;
  int64_t seq = 0;
  uint64_t session = 0;
  int32_t service = 0;
  RrsStatus status = RrsStatus::Ok;
  int32_t code = 0;  // a failure's message code (RcsCode), 0: none
  std::string text;
  // results, by service
  int32_t rrs_version = 0, axes = 0;  // INITIALIZE
  std::string robot;
  StepOutput step;                    // GET_NEXT_STEP
  std::optional<RcsMessage> message;  // GET_MESSAGE (none queued: nullopt)
  Session::RobotStamp stamp;          // GET_ROBOT_STAMP
  Iso3 pose = Iso3::Identity();       // GET_FORWARD_KINEMATIC
  int32_t status_bits = 0, turn_bits = 0;
  VecX joints;                        // GET_INVERSE_KINEMATIC, GET_HOME_JOINT_POSITION
  int32_t target_id = 0;              // GET_CURRENT_TARGETID
  Session::RcsParameter parameter;    // GET_RCS_DATA
  std::vector<SessionInfo> sessions;  // LIST_SESSIONS
  std::string server_id;              // the job services: the server whose queue it is
  std::vector<jobs::JobInfo> jobs;    // JOB_SUBMIT, JOB_STATUS, JOB_CANCEL: the job; JOB_LIST: the jobs
  std::vector<jobs::FileInfo> files;  // JOB_FILES
  jobs::Chunk chunk;                  // JOB_READ
  int64_t chunk_offset = 0;
};

// A request sample and the memory its sequences point into.
struct EncodedCall {
  rds_wire_Request sample{};
  std::vector<rds_wire_MotionSpec> motions;
};
void encode(const Call& c, EncodedCall& out);  // points into c: c must live until the sample is written
// The call of a request sample; a problem names a field whose enumeration value is out of range, or an
// unknown service.
Problem decode(const rds_wire_Request& w, Call& c);

struct EncodedReply {
  rds_wire_Reply sample{};
  std::vector<rds_wire_SessionInfo> sessions;
  std::vector<rds_wire_JobStatus> jobs;
  std::vector<rds_wire_JobFile> files;
};
void encode(const Reply& r, EncodedReply& out);  // points into r
Reply decode(const rds_wire_Reply& w);

// A job's status as the wire carries it (replies and the job topic); its text fields point into `job`.
void to_wire(const jobs::JobInfo& job, const std::string& server_id, rds_wire_JobStatus& w);
jobs::JobInfo from_wire(const rds_wire_JobStatus& w);
bool job_service(int32_t service);  // one of JOB_*

// Whether the wire knows a service id (every case of the Call union, and the services without arguments).
bool known_service(int32_t service);
const char* service_name(int32_t service);

}  // namespace rds::wire
