// The `soilunit` command-line binary: parses the command line, runs the chosen
// subcommand, and turns its errors into a message on stderr and an exit code.
#include <exception>
#include <iostream>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "core/error.hpp"
#include "core/version.hpp"
#include "decks/engine_triaxial.hpp"
#include "io/output.hpp"
#include "sqlite_handle.hpp"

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
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const soilunit::InputError& e) {
    std::cerr << "soilunit: input error: " << e.what() << '\n';
    return soilunit::kExitInputError;
  } catch (const soilunit::SimulationError& e) {
    std::cerr << "soilunit: simulation error: " << e.what() << '\n';
    return soilunit::kExitSimulationError;
  } catch (const soilunit::OutputError& e) {
    std::cerr << "soilunit: output error: " << e.what() << '\n';
    return soilunit::kExitOutputError;
  } catch (const soilunit::library::LibraryError& e) {
    std::cerr << "soilunit: library error: " << e.what() << '\n';
    return soilunit::kExitLibraryError;
  } catch (const soilunit::decks::EngineRunError& e) {
    std::cerr << "soilunit: engine error: " << e.what() << '\n';
    return soilunit::kExitEngineError;
  } catch (const std::exception& e) {
    std::cerr << "soilunit: error: " << e.what() << '\n';
    return soilunit::kExitOtherError;
  }
  return soilunit::kExitOk;
}
