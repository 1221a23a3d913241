// One file per subcommand (src/cli/cmd_<name>.cpp); each adds itself to the
// CLI11 app. A command's callback runs its work and throws cf::UserError for
// anything the user can fix (main prints it, exit 1); any other exception is
// an internal failure (exit 2). `--json` output goes to stdout and nothing
// else does.
#pragma once

#include <CLI/CLI.hpp>

namespace cf::cli {

void add_cycle_command(CLI::App& app);     // calforge cycle info
void add_export_command(CLI::App& app);    // calforge export
void add_regen_command(CLI::App& app);     // calforge regen build
void add_validate_command(CLI::App& app);  // calforge validate
void add_run_command(CLI::App& app);       // calforge run
void add_ev_command(CLI::App& app);        // calforge ev simulate|experiments
void add_ems_command(CLI::App& app);       // calforge ems simulate|compare|experiments
void add_study_command(CLI::App& app);     // calforge study
void add_a2l_command(CLI::App& app);       // calforge a2l update

}  // namespace cf::cli
