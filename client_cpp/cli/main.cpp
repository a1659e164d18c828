// rds: the RDS command line. JSON on stdout; errors as one line "error: ..." on stderr with exit code 2.
#include <iostream>

#include "client_cpp/cli/cli_util.hpp"
#include "client_cpp/cli/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"rds — Realistic Dynamic Simulation of robots (SI units, radians unless a flag says _deg)"};
  app.require_subcommand(1);
  rds::cli::add_kinematics_commands(app);
  rds::cli::add_dynamics_commands(app);
  rds::cli::add_swing_command(app);
  rds::cli::add_design_command(app);
  rds::cli::add_plan_command(app);
  rds::cli::add_simulate_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "error: " << e.what() << " (see rds --help)\n";
    return 2;
  } catch (const rds::cli::UsageError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
