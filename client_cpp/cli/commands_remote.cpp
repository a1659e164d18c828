// rds servers | sessions: what the rds-server processes on a DDS domain offer and host.
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <thread>

#include "client_cpp/cli/commands.hpp"
#include "client_cpp/cli/remote.hpp"
#include "idl/wire_contract.hpp"
#include "sim/core/input_text.hpp"

namespace rds::cli {
namespace {

int domain_of(const RemoteArgs& a) {
  return dds_domain(a.domain);
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ",") + x;
  return s.empty() ? "-" : s;
}

void run_servers(const RemoteArgs& a) {
  auto c = connect_client(a);
  std::this_thread::sleep_for(std::chrono::duration<double>(a.wait_s));  // announcements arrive meanwhile
  const std::vector<client::ServerInfo> all = c->servers();
  std::printf("%-24s %-10s %-12s %-6s %-8s %-8s %s\n", "SERVER", "SESSIONS", "LOAD", "PID", "THREADS", "LATE",
              "MODELS");
  for (const client::ServerInfo& s : all)
    std::printf("%-24s %-10s %-12s %-6lld %-8d %-8llu %s\n", s.id.c_str(),
                (std::to_string(s.sessions) + "/" + std::to_string(s.capacity)).c_str(),
                format_text("%.0f %%", 100 * s.load).c_str(), s.pid, s.threads,
                static_cast<unsigned long long>(s.missed), join(s.models).c_str());
  if (all.empty())
    std::fprintf(stderr, "rds servers: no server announced itself on domain %d within %g s\n", domain_of(a),
                 a.wait_s);
}

void run_sessions(const RemoteArgs& a) {
  auto c = connect_client(a);
  std::vector<std::string> ids;
  if (!a.server.empty()) {
    ids.push_back(find_server(*c, a).id);
  } else {
    std::this_thread::sleep_for(std::chrono::duration<double>(a.wait_s));
    for (const client::ServerInfo& s : c->servers()) ids.push_back(s.id);
  }
  static const char* const modes[] = {"on demand", "streaming", "failed", "stream done"};
  std::printf("%-24s %-8s %-20s %-14s %-12s %-10s %-8s %s\n", "SERVER", "SESSION", "ROBOT", "MODE",
              "SIMULATED", "STEPS", "LATE", "OWNER");
  for (const std::string& id : ids) {
    const client::Reply r = c->list_sessions(id, a.wait_s + 2);
    if (static_cast<int>(r.status) < 0)
      throw std::runtime_error("LIST_SESSIONS on " + id + ": " + r.text + " (" +
                               std::string(to_string(r.status)) + ")");
    for (const wire::SessionInfo& s : r.sessions)
      std::printf("%-24s %-8llu %-20s %-14s %-12s %-10llu %-8llu %s\n", id.c_str(),
                  static_cast<unsigned long long>(s.session), s.robot.c_str(),
                  s.mode >= 0 && s.mode < 4 ? modes[s.mode] : "?", format_text("%.3f s", s.elapsed_s).c_str(),
                  static_cast<unsigned long long>(s.steps), static_cast<unsigned long long>(s.missed),
                  s.owner.hex().substr(0, 12).c_str());
  }
}

}  // namespace

void add_remote_options(CLI::App* sub, RemoteArgs& a, bool with_server, const std::string& server_help) {
  if (with_server) sub->add_option("--server", a.server, server_help);
  sub->add_option("--domain", a.domain, "DDS domain id, 0..232 (default: $RDS_DOMAIN, else 0)")
      ->check(CLI::Range(0, 232));
  sub->add_option("--wait", a.wait_s, "how long to look for servers [s] (default 3)")
      ->check(CLI::Range(0.0, 600.0));
  add_secure_option(sub, a);
}

void add_secure_option(CLI::App* sub, RemoteArgs& a) {
  sub->add_option("--secure", a.secure,
                  "DDS Security: your identity's file (docs/security.md; default $RDS_SECURE, else none)");
}

std::unique_ptr<client::Client> connect_client(const RemoteArgs& a) {
  client::ClientOptions o{domain_of(a), 10, {}};
  dds_security(a.secure, &o.secure);  // a bad file is misuse (exit 2), not a failure of DDS
  auto c = client::Client::connect(o);
  if (!c) throw std::runtime_error("DDS: " + c.error());
  return std::move(c).value();
}

client::ServerInfo find_server(client::Client& c, const RemoteArgs& a) {
  if (auto s = c.wait_for_server(a.server, a.wait_s)) {
    if (const std::string why = wire::other_wire(s->id, s->version); !why.empty())
      throw std::runtime_error("--server " + a.server + ": " + why);
    return *s;
  }
  std::string seen;
  for (const client::ServerInfo& s : c.servers())
    seen += (seen.empty() ? "" : ", ") + s.id + " (" + std::to_string(s.sessions) + "/" +
            std::to_string(s.capacity) + ")";
  throw std::runtime_error(
      "--server " + a.server + ": " +
      (a.server == "auto" ? std::string("no server with a free session") : "no server " + a.server) +
      format_text(" discovered within %g s", a.wait_s) + " on domain " + std::to_string(domain_of(a)) +
      (seen.empty() ? " (none announced itself)" : " (servers seen: " + seen + ")"));
}

void add_remote_commands(CLI::App& app) {
  auto servers = std::make_shared<RemoteArgs>();
  CLI::App* s =
      app.add_subcommand("servers", "the rds-server processes on a DDS domain (their announcements)");
  add_remote_options(s, *servers, false, "");
  s->callback([servers] { run_servers(*servers); });

  auto sessions = std::make_shared<RemoteArgs>();
  CLI::App* l = app.add_subcommand("sessions", "the sessions hosted by one server or by every server");
  add_remote_options(l, *sessions, true, "one server's id (default: every server discovered)");
  l->callback([sessions] { run_sessions(*sessions); });
}

}  // namespace rds::cli
