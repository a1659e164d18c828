#pragma once
// Subcommand registration; each file adds its subcommands to the app.
#include <CLI/CLI.hpp>

namespace rds::cli {

void add_kinematics_commands(CLI::App& app);  // model check, fk, ik, jacobian
void add_dynamics_commands(CLI::App& app);    // id, fd, mass, demo
void add_swing_command(CLI::App& app);        // swing
void add_design_command(CLI::App& app);       // design
void add_plan_command(CLI::App& app);         // plan
void add_simulate_command(CLI::App& app);     // simulate (local or --server)
void add_remote_commands(CLI::App& app);      // servers, sessions
void add_iso9283_command(CLI::App& app);      // iso9283 (plan, run)
void add_job_command(CLI::App& app);          // job (submit, list, status, cancel, result, delete)

}  // namespace rds::cli
