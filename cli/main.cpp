// The `soilunit` command-line binary: parses the command line, runs the chosen
// subcommand, and turns its errors into a message on stderr and an exit code.
#include <exception>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "core/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"soilunit: discrete-element engine for granular soil"};
  app.set_version_flag("--version", std::string("soilunit ") + soilunit::version() + " (" + soilunit::git_commit() + ")");
  app.require_subcommand(1);
  soilunit::register_run_command(app);
  soilunit::register_bench_command(app);
  soilunit::register_lab_commands(app);
  soilunit::register_shear_command(app);
  soilunit::register_study_command(app);
  soilunit::register_library_commands(app);
  soilunit::register_crosscheck_command(app);
  soilunit::register_convert_command(app);
  soilunit::register_suggest_command(app);
  soilunit::register_fullsize_command(app);
  soilunit::register_assemble_command(app);
  soilunit::register_geostatic_command(app);
  // An unknown command reads as one, not as "A subcommand is required".
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    std::string commands;
    const CLI::App& registered = app;
    for (const CLI::App* sub : registered.get_subcommands([](const CLI::App*) { return true; })) {
      known = known || sub->get_name() == argv[1];
      commands += (commands.empty() ? "" : ", ") + sub->get_name();
    }
    if (!known) {
      std::cerr << "soilunit: input error: unknown command \"" << argv[1] << "\"; the commands are " << commands
                << " (soilunit --help)\n";
      return soilunit::kExitInputError;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints the message (or the help, or the version); every refused
    // command line is bad input, exit 2, whatever CLI11's own code (105, 109...).
    return app.exit(e) == 0 ? soilunit::kExitOk : soilunit::kExitInputError;
  } catch (...) {
    return soilunit::exit_code_of(std::current_exception(), &std::cerr);
  }
  return soilunit::kExitOk;
}
