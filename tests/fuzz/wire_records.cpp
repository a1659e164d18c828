#include "tests/fuzz/wire_records.hpp"

#include <dds/ddsi/ddsi_serdata.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "idl/calls.hpp"
#include "sim/core/input_text.hpp"
#include "tests/fixtures/build_paths.hpp"

namespace rds::fuzz {

std::vector<std::string_view> split_records(const uint8_t* data, size_t size) {
  std::vector<std::string_view> records;
  size_t at = 0;
  while (at + 2 <= size && records.size() < kMaxCalls) {
    const size_t n = std::min<size_t>(data[at] | (size_t{data[at + 1]} << 8), size - at - 2);
    records.emplace_back(reinterpret_cast<const char*>(data + at + 2), n);
    at += 2 + n;
  }
  return records;
}

uint64_t session_for(uint64_t k, const std::vector<uint64_t>& opened) {
  if (k == 0 || opened.empty()) return k;
  return opened[(k - 1) % opened.size()];
}

namespace {

using wire::Call;

Call service(int32_t s, uint64_t session = 1) {
  Call c;
  c.service = s;
  c.session = session;
  c.server_id = "fuzz";
  return c;
}
Call initialize(const std::string& model) {
  Call c = service(rds_wire_INITIALIZE, 0);
  c.model_name = model;
  return c;
}
Call with_joints(int32_t s, VecX q) {
  Call c = service(s);
  c.joints = std::move(q);
  return c;
}
Call with_value(int32_t s, double v) {
  Call c = service(s);
  c.value = v;
  return c;
}
Call with_selection(int32_t s, int32_t v) {
  Call c = service(s);
  c.selection = v;
  return c;
}
Call ptp_to(VecX q, int id) {
  Call c = service(rds_wire_SET_NEXT_TARGET);
  c.target_id = id;
  c.target.q = std::move(q);
  return c;
}
VecX six(double a, double b, double c, double d, double e, double f) {
  VecX q(6);
  q << a, b, c, d, e, f;
  return q;
}

std::string small_spec() {
  return R"({"format": "rds-iso9283/1", "model": "puma560", "rated": {"vel_cp": 0.3}, "tests": ["line"],
 "cube": {"centre_m": [0.655, 0, 0], "side_m": 0.357}, "conditions": {"speed_pct": [50], "load_pct": [100],
 "planner": ["smooth"], "flyby": ["exact"], "dynamics": ["none"]}})";
}

std::map<std::string, std::vector<Call>> scenarios() {
  const VecX home = VecX::Zero(6), q1 = six(0.3, -0.2, 0.4, 0.1, 0.5, -0.3);
  std::map<std::string, std::vector<Call>> s;
  s["ptp_steps"] = {initialize("puma560"),
                    with_joints(rds_wire_SET_INITIAL_POSITION, home),
                    ptp_to(q1, 7),
                    service(rds_wire_GET_NEXT_STEP),
                    service(rds_wire_GET_NEXT_STEP),
                    service(rds_wire_GET_NEXT_STEP),
                    service(rds_wire_GET_CURRENT_TARGETID),
                    service(rds_wire_GET_MESSAGE)};
  Call lin = service(rds_wire_SET_NEXT_TARGET);
  lin.target_id = 2;
  lin.target.X_WT = Iso3(Eigen::Translation3d(0.5, 0.1, 0.2));
  s["lin_steps"] = {initialize("puma560"),
                    with_joints(rds_wire_SET_INITIAL_POSITION, q1),
                    with_selection(rds_wire_SELECT_MOTION_TYPE, static_cast<int>(MotionType::Lin)),
                    lin,
                    service(rds_wire_GET_NEXT_STEP),
                    service(rds_wire_GET_NEXT_STEP),
                    service(rds_wire_FINISH_PROGRAM),
                    service(rds_wire_GET_NEXT_STEP)};
  Call json = initialize("");
  std::ifstream planar(rds::test::source_dir() + "/models/puma560.json");
  json.model_json.assign(std::istreambuf_iterator<char>(planar), {});
  Call fk = with_joints(rds_wire_GET_FORWARD_KINEMATIC, q1);
  Call ik = service(rds_wire_GET_INVERSE_KINEMATIC);
  ik.target.X_WT = Iso3(Eigen::Translation3d(0.5, 0.2, 0.1));
  ik.joints = home;
  s["model_json_kinematics"] = {json,
                                fk,
                                ik,
                                service(rds_wire_GET_HOME_JOINT_POSITION),
                                service(rds_wire_GET_ROBOT_STAMP),
                                service(rds_wire_LIST_SESSIONS, 0)};
  Call stream = service(rds_wire_START_STREAM);
  stream.program.q_start = home;
  MotionSpec m;
  m.target.q = q1;
  m.id = 1;
  stream.program.motions = {m, m};
  stream.program.motions[0].target.q = home;
  stream.pace = 0;
  Call motion = service(rds_wire_SET_MOTION);
  motion.motion = m;
  s["stream"] = {initialize("kr16"),
                 stream,
                 service(rds_wire_LIST_SESSIONS, 0),
                 service(rds_wire_STOP_STREAM),
                 motion,
                 service(rds_wire_GET_NEXT_STEP),
                 service(rds_wire_RESET)};
  Call payload = service(rds_wire_SET_PAYLOAD_PARAMETER);
  payload.payload.mass = 2.5;
  payload.payload.com = Vec3(0, 0, 0.05);
  payload.payload.inertia = Mat3::Identity() * 0.003;
  Call wrench = service(rds_wire_SET_TCP_WRENCH);
  wrench.wrench << 0, 0, -10, 0, 0, 0.5;
  Call criterion = service(rds_wire_SET_FLYBY_CRITERIA_PARAMETER);
  criterion.criterion = 1;
  criterion.value = 0.01;
  Call approx = service(rds_wire_SET_FLYBY_CRITERION);
  approx.approx = Approx::distance(0.02);
  s["settings"] = {initialize("puma560"),
                   with_value(rds_wire_SET_INTERPOLATION_TIME, 0.012),
                   with_selection(rds_wire_SELECT_PLANNER, 1),
                   with_joints(rds_wire_SET_JOINT_SPEEDS, six(1, 1, 1, 0.5, 0.5, 0.5)),
                   with_value(rds_wire_SET_OVERRIDE_SPEED, 0.5),
                   with_selection(rds_wire_SELECT_FLYBY_MODE, 1),
                   criterion,
                   approx,
                   payload,
                   wrench,
                   with_selection(rds_wire_SELECT_DYNAMICS, 1),
                   with_value(rds_wire_SET_CARTESIAN_POSITION_SPEED, 0.2),
                   with_selection(rds_wire_SELECT_POINT_ACCURACY, 1),
                   service(rds_wire_CANCEL_FLYBY_CRITERIA),
                   with_joints(rds_wire_SET_INITIAL_POSITION, home),
                   service(rds_wire_STOP_MOTION),
                   service(rds_wire_CONTINUE_MOTION)};
  Call first = service(rds_wire_GET_RCS_DATA);
  first.first_next = 1;
  Call modify = service(rds_wire_MODIFY_RCS_DATA);
  modify.id = "ipo_cycle_s";
  modify.contents = "0.008";
  Call frames = service(rds_wire_SELECT_WORK_FRAMES);
  frames.tool = Iso3(Eigen::Translation3d(0, 0, 0.1));
  s["rcs_data"] = {initialize("puma560"),
                   first,
                   modify,
                   frames,
                   with_value(rds_wire_SET_JOINT_SPEED_FRACTION, 0.5),
                   with_joints(rds_wire_SET_JOINT_ACCELERATIONS, six(0.5, 0.5, 0.5, 0.9, 0.9, 0.9)),
                   service(rds_wire_CANCEL_MOTION),
                   service(rds_wire_TERMINATE)};
  Call submit = service(rds_wire_JOB_SUBMIT, 0);
  submit.spec_json = small_spec();
  submit.job_name = "fuzz_spec.json";
  submit.identity = "fuzz";
  Call status = service(rds_wire_JOB_STATUS, 0);
  status.job = 1;
  status.identity = "fuzz";
  Call read = service(rds_wire_JOB_READ, 0);
  read.job = 1;
  read.file = "results.json";
  read.length = 4096;
  Call list = service(rds_wire_JOB_LIST, 0);
  list.all_owners = true;
  Call files = service(rds_wire_JOB_FILES, 0);
  files.job = 1;
  for (Call* c : {&list, &files, &read}) c->identity = "fuzz";
  s["jobs"] = {submit, status, list, files, read};
  return s;
}

std::string serialised(const Call& c, const ddsi_sertype* type) {
  wire::EncodedCall e;
  wire::encode(c, e);
  ddsi_serdata* sd = ddsi_serdata_from_sample(type, SDK_DATA, &e.sample);
  std::string bytes(ddsi_serdata_size(sd), '\0');
  ddsi_serdata_to_ser(sd, 0, bytes.size(), bytes.data());
  ddsi_serdata_unref(sd);
  return bytes;
}

}  // namespace

void write_wire_seeds(const std::string& dir, const ddsi_sertype* request_type) {
  std::filesystem::create_directories(dir);
  for (const auto& [name, calls] : scenarios()) {
    std::string input;
    for (const Call& c : calls) {
      const std::string record = serialised(c, request_type);
      const size_t n = std::min<size_t>(record.size(), 0xffff);  // (a longer record is cut by the length)
      input += static_cast<char>(n & 0xff);
      input += static_cast<char>(n >> 8);
      input += record;
    }
    std::ofstream(dir + "/" + name + ".bin", std::ios::binary) << input;
  }
}

}  // namespace rds::fuzz
