// rds-fastdds: a client of rds-server on eProsima Fast DDS (the second DDS vendor on the wire, docs/wire.md
// "A second vendor: Fast DDS"), as an OLP front-end built on Fast DDS would be. It lists the servers it
// discovers, and runs a robot program on one — by GET_NEXT_STEP, or streamed by the server — reading the
// session's state stream beside it. JSON on stdout; errors as one line "error: ..." on stderr: exit code 2
// for misuse and bad input, 1 for a run that failed or a server that did not answer.
#include <cstdlib>
#include <iostream>
#include <map>

#include "client_cpp/cli/cli_util.hpp"
#include "client_cpp/fastdds/fast_client.hpp"
#include "idl/wire_contract.hpp"
#include "sim/core/input_text.hpp"
#include "sim/rcs/program_json.hpp"
#include "sim/session/run_trace.hpp"

#if defined(__SANITIZE_ADDRESS__)
// Debian's libfastrtps 2.9 deletes its statistics readers through a base of another size (a sized delete of
// 56 bytes for 64 allocated, in RTPSReader::~RTPSReader): ASan's new-delete-type-mismatch aborts on it at
// every exit. That is Fast DDS's, not this program's; the check stays on for everything else ASan sees.
extern "C" const char* __asan_default_options() {
  return "new_delete_type_mismatch=0";
}
#endif

namespace rds::fastdds {
namespace {

struct Common {
  int domain = -1;  // -1: $RDS_DOMAIN, else 0
  ParticipantOptions participant;
  std::string secure;  // DDS Security: the identity's file ("": $RDS_SECURE, else none)
  double wait_s = 5;   // how long to look for servers
};

struct SimulateArgs {
  std::string model, program, server = "auto", out, state_out;
  DynamicsBackend dynamics = DynamicsBackend::Ode;
  bool stream = false;
  double pace = 0;
  double timeout_s = 10;
};

std::unique_ptr<Client> connect(const Common& c) {
  ParticipantOptions options = c.participant;
  options.security = cli::dds_security(c.secure);
  auto client = Client::connect(cli::dds_domain(c.domain), options);
  if (!client) throw std::runtime_error(client.error());
  return std::move(client).value();
}

nlohmann::json server_json(const ServerSeen& s) {
  return {{"id", s.id},
          {"version", s.version},
          {"models", s.models},
          {"sessions", s.sessions},
          {"capacity", s.capacity},
          {"pid", s.pid}};
}

void run_servers(const Common& c) {
  auto client = connect(c);
  nlohmann::json out = nlohmann::json::array();
  for (const ServerSeen& s : client->servers(c.wait_s)) out.push_back(server_json(s));
  cli::print_json(out);
}

// A trace file of StepOutputs, as `rds simulate --out` writes it.
struct Trace {
  std::optional<cli::OutputFile> file;
  Trace(const std::string& path, const std::string& flag, int nq) {
    if (path.empty()) return;
    file.emplace(path, flag);
    (**file).precision(12);
    csv_header(**file, nq);
  }
  void add(const StepOutput& o) {
    if (file) csv_row(**file, o);
  }
  void close() {
    if (file) file->close();
  }
};

// The state stream of one session, in step order, with what it lacks.
struct StateLog {
  std::map<uint64_t, StateStep> steps;
  void add(std::vector<StateStep> got) {
    for (StateStep& s : got) steps.emplace(s.step, std::move(s));
  }
  uint64_t missing(uint64_t upto) const {
    uint64_t n = 0;
    for (uint64_t k = 1; k <= upto; ++k) n += !steps.count(k);
    return n;
  }
};

// On demand: the program through the session by the RRS services, one GET_NEXT_STEP per IPO cycle.
RunResult run_on_demand(Client& client, const ServerSeen& server, uint64_t session, const RobotModel& m,
                        const Program& program, const SimulateArgs& a, StateLog& log, uint64_t& steps) {
  auto started = ProgramRunner::start(std::make_unique<Port>(client, server.id, session, a.timeout_s), m,
                                      program.settings.ipo_cycle, program, RunSetup{});
  if (!started) throw std::runtime_error(started.error());
  Trace trace(a.out, "--out", m.nq);
  StepOutput o;
  while (started.value().next(o)) {
    trace.add(o);
    ++steps;
    log.add(client.take_state(server.id, session));
  }
  trace.close();
  // The stream's last samples may come after the last reply (two writers, no order between them).
  for (int k = 0; k < 50 && log.missing(steps) > 0; ++k) {
    client.wait_state(0.1);
    log.add(client.take_state(server.id, session));
  }
  return started.value().result();
}

// Streamed: the server runs the program; its steps come only by the state stream.
RunResult run_streamed(Client& client, const ServerSeen& server, uint64_t session, const Program& program,
                       const SimulateArgs& a, StateLog& log, uint64_t& steps) {
  fw::CallArgs args;
  args.stream(stream_args(program, RunSetup{}, a.pace));
  const Reply r = client.call(server.id, session, args, "START_STREAM", a.timeout_s);
  if (r.status != RrsStatus::Ok) throw std::runtime_error(r.text);
  RunResult result;
  for (;;) {
    if (!client.wait_state(a.timeout_s))
      throw std::runtime_error("the state stream stopped (no sample in " + format_text("%g s", a.timeout_s) +
                               ")");
    log.add(client.take_state(server.id, session));
    if (log.steps.empty() || log.steps.rbegin()->second.stream_status == 0) continue;
    const StateStep& end = log.steps.rbegin()->second;
    result.ok = end.stream_status == 1;
    result.cycle_time_s = end.cycle_time_s;
    result.stopped = end.stopped;
    result.status = end.stream_status < 0 && end.stream_status > -1000
                        ? static_cast<RrsStatus>(end.stream_status)
                        : RrsStatus::Ok;
    steps = end.step - 1;  // (the last sample only says how it ended)
    result.simulated_s = steps ? log.steps.at(steps).output.elapsed_s : 0;
    log.steps.erase(end.step);
    return result;
  }
}

void run_simulate(const Common& c, const SimulateArgs& a) {
  const RobotModelPtr m = cli::load_model_or_throw(a.model);
  auto program = load_program(a.program, *m);
  if (!program) throw cli::UsageError(program.error());
  auto text = read_text_file(a.model, wire::kMaxModelJsonBytes, "model file");
  if (!text) throw cli::UsageError(text.error());
  if (a.pace < 0 || a.pace > 100)
    throw cli::UsageError("--pace: must be in [0, 100] (got " + format_text("%g", a.pace) + ")");
  auto client = connect(c);
  const std::optional<ServerSeen> server = client->wait_for_server(a.server, c.wait_s);
  if (!server) {
    std::string seen;
    for (const ServerSeen& s : client->servers(0)) seen += (seen.empty() ? "" : ", ") + s.id;
    throw std::runtime_error("no server " + a.server + " discovered in " + format_text("%g s", c.wait_s) +
                             (seen.empty() ? " (none at all)" : " (seen: " + seen + ")"));
  }
  if (const std::string why = wire::other_wire(server->id, server->version); !why.empty())
    throw std::runtime_error(why);
  if (!client->wait_state_matched(c.wait_s))
    throw std::runtime_error("the state stream of server " + server->id + " did not match");
  // INITIALIZE with the model document as read (the server validates it as `rds model check` does) and the
  // options `rds simulate` gives a session.
  SessionOptions options;
  options.dynamics = a.dynamics;
  options.planner = program->settings;
  fw::InitializeArgs init;
  init.model_json(text.value());
  init.options(to_fast(options));
  fw::CallArgs args;
  args.init(init);
  const Reply opened = client->call(server->id, 0, args, "INITIALIZE", a.timeout_s);
  if (opened.status != RrsStatus::Ok) {
    const std::string why = opened.text + " (" + std::string(to_string(opened.status)) + ")";
    if (opened.status == RrsStatus::InvalidArgument) throw cli::UsageError(why);
    throw std::runtime_error(why);
  }
  const uint64_t session = opened.session;
  StateLog log;
  uint64_t steps = 0;
  const RunResult r = a.stream ? run_streamed(*client, *server, session, *program, a, log, steps)
                               : run_on_demand(*client, *server, session, *m, *program, a, log, steps);
  Trace state(a.state_out, "--state-out", m->nq);
  for (const auto& [k, s] : log.steps) state.add(s.output);
  state.close();
  fw::CallArgs bye;
  bye.none(0);
  bye._d(fw::TERMINATE);
  const Reply closed = client->call(server->id, session, bye, "TERMINATE", a.timeout_s);
  nlohmann::json messages = nlohmann::json::array();
  for (const RcsMessage& msg : r.messages) messages.push_back(cli::message_json(msg));
  cli::print_json({{"ok", r.ok},
                   {"dds", "eProsima Fast DDS"},
                   {"server", server->id},
                   {"session", session},
                   {"mode", a.stream ? "streamed" : "on demand"},
                   {"steps", steps},
                   {"state_samples", log.steps.size()},
                   {"state_missing", log.missing(steps)},
                   {"cycle_time_s", r.cycle_time_s},
                   {"simulated_s", r.simulated_s},
                   {"terminated", closed.status == RrsStatus::Ok},
                   {"messages", messages}});
  if (!r.ok) throw std::runtime_error(failure_text(a.program, r));
}

void add_common(CLI::App* sub, Common& c) {
  sub->add_option("--domain", c.domain, "DDS domain id, 0..232 (default: $RDS_DOMAIN, else 0)")
      ->check(CLI::Range(0, 232));
  sub->add_option("--interface", c.participant.interface,
                  "the address of the network interface to use (UDPv4; default 127.0.0.1)");
  sub->add_option("--peer", c.participant.peers,
                  "where to send discovery, unicast (repeatable; default 127.0.0.1)");
  sub->add_option("--wait", c.wait_s, "how long to look for servers [s] (default 5)")
      ->check(CLI::Range(0.0, 600.0));
  sub->add_option(
      "--secure", c.secure,
      "DDS Security: this identity's file (rds-security/1, scripts/make-pki.sh; default $RDS_SECURE)");
}

}  // namespace
}  // namespace rds::fastdds

int main(int argc, char** argv) {
  using namespace rds::fastdds;
  CLI::App app{"rds-fastdds — an rds-server client on eProsima Fast DDS (docs/wire.md)"};
  app.require_subcommand(1);
  auto common = std::make_shared<Common>();
  auto sim = std::make_shared<SimulateArgs>();
  CLI::App* servers = app.add_subcommand("servers", "the servers announced on the domain, as JSON");
  add_common(servers, *common);
  servers->callback([common] { run_servers(*common); });
  CLI::App* simulate =
      app.add_subcommand("simulate", "run a robot program on a server, as `rds simulate --server`");
  add_common(simulate, *common);
  simulate->add_option("--model", sim->model, "robot model file, sent inline")->required();
  simulate->add_option("--program", sim->program, "robot program file (docs/program-format.md)")->required();
  simulate->add_option("--server", sim->server, "a server id, or auto (the first with room; default)");
  rds::cli::add_enum_option(simulate, "--dynamics", sim->dynamics, rds::kDynamicsBackendNames,
                            "ode (default), reference, or none (kinematic only)");
  simulate->add_option("--out", sim->out, "CSV per IPO step from the replies, as `rds simulate --out`");
  simulate->add_option("--state-out", sim->state_out, "the same CSV from the session's state stream");
  simulate->add_flag("--stream", sim->stream,
                     "the server runs the program (START_STREAM): steps by the state stream only");
  simulate->add_option("--pace", sim->pace, "--stream: × real time (0: as fast as it can; default)");
  simulate->add_option("--timeout", sim->timeout_s, "per call [s] (default 10)");
  simulate->callback([common, sim] { run_simulate(*common, *sim); });
  rds::cli::strict_numbers(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "error: " << e.what() << " (see rds-fastdds --help)\n";
    return 2;
  } catch (const rds::cli::UsageError& e) {
    std::cerr << "error: " << rds::one_line(e.what()) << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cout.flush();
    std::cerr << "error: " << rds::one_line(e.what()) << "\n";
    return 1;
  }
  return 0;
}
