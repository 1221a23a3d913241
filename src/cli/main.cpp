// calforge: one program, subcommands (SPEC Part D). Exit codes: 0 success,
// 1 user error (one line per problem on stderr), 2 internal failure, 130
// interrupted by Ctrl-C (finished work kept).
#include <iostream>

#include "calforge/version.hpp"
#include "cli/commands.hpp"
#include "core/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"calforge: calibration tables for electrified powertrains", "calforge"};
  app.set_version_flag("--version", std::string("calforge ") + cf::kVersion);
  app.require_subcommand(1);
  cf::cli::add_run_command(app);
  cf::cli::add_cycle_command(app);
  cf::cli::add_regen_command(app);
  cf::cli::add_ev_command(app);
  cf::cli::add_export_command(app);
  cf::cli::add_validate_command(app);
  cf::cli::add_ems_command(app);
  cf::cli::add_study_command(app);
  cf::cli::add_a2l_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);  // prints CLI11's message and usage hint on stderr
    return 1;
  } catch (const cf::Interrupted& e) {
    std::cerr << "interrupted: " << e.what() << '\n';
    return 130;
  } catch (const cf::UserError& e) {
    for (const auto& p : e.problems()) std::cerr << "error: " << p.str() << '\n';
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << '\n';
    return 2;
  }
  return 0;
}
