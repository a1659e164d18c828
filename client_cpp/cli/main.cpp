// rds: the RDS command line. JSON on stdout; errors as one line "error: ..." on stderr: exit code 2 for
// misuse and bad input, 1 for a valid question without an answer (or a result that could not be written).
#include <cerrno>
#include <cstring>
#include <iostream>
#include <new>

#include "client_cpp/cli/cli_util.hpp"
#include "client_cpp/cli/commands.hpp"
#include "sim/core/input_text.hpp"

namespace {

// One line, whatever the text holds (a value echoed from a file may contain newlines).
int report(const std::string& what, int code) {
  std::cout.flush();
  std::cerr << "error: " << rds::one_line(what) << "\n";
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rds — Realistic Dynamic Simulation of robots (SI units, radians unless a flag says _deg)"};
  app.require_subcommand(1);
  rds::cli::add_kinematics_commands(app);
  rds::cli::add_dynamics_commands(app);
  rds::cli::add_swing_command(app);
  rds::cli::add_design_command(app);
  rds::cli::add_plan_command(app);
  rds::cli::add_simulate_command(app);
  rds::cli::add_remote_commands(app);
  rds::cli::add_iso9283_command(app);
  rds::cli::add_job_command(app);
  rds::cli::strict_numbers(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return report(std::string(e.what()) + " (see rds --help)", 2);
  } catch (const rds::cli::UsageError& e) {
    return report(e.what(), 2);
  } catch (const std::bad_alloc&) {  // every budget is checked before the work; this is a bug to report
    return report("out of memory (an input passed every budget check: please report it)", 1);
  } catch (const std::exception& e) {
    return report(e.what(), 1);
  }
  std::cout.flush();
  if (!std::cout)
    return report(std::string("writing the result to standard output failed: ") + std::strerror(errno), 1);
  return 0;
}
