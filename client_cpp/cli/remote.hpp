#pragma once
// The remote side of the rds command line: which DDS domain, which server, how long to look for it.
#include <memory>
#include <string>

#include "client_cpp/cli/cli_util.hpp"
#include "client_cpp/client/client.hpp"

namespace rds::cli {

struct RemoteArgs {
  std::string server;  // a server id, or "auto" (the least loaded); "" where the command runs locally
  int domain = -1;     // -1: $RDS_DOMAIN, else 0
  double wait_s = 3;   // how long to look for servers
  std::string secure;  // DDS Security: the identity's file ("": $RDS_SECURE, else none)
};
// --secure on a remote subcommand.
void add_secure_option(CLI::App* sub, RemoteArgs& args);
// --domain and --wait on a remote subcommand (and --server when `with_server`).
void add_remote_options(CLI::App* sub, RemoteArgs& args, bool with_server, const std::string& server_help);

// A client on the domain (exit 1 naming the reason when DDS cannot start).
std::unique_ptr<client::Client> connect_client(const RemoteArgs& args);
// The server asked for, discovered within --wait; else an error listing the servers that were seen.
client::ServerInfo find_server(client::Client& c, const RemoteArgs& args);

void add_remote_commands(CLI::App& app);  // servers, sessions

}  // namespace rds::cli
