// Subcommands of the `soilunit` binary. Each registers itself on the root
// CLI::App; its callback reports failure by throwing (InputError,
// SimulationError, OutputError, ...), and main.cpp maps the exception to the
// exit codes below and prints the message on stderr, so every command fails
// the same way.
#pragma once

#include <exception>
#include <iosfwd>

namespace CLI {
class App;
}

namespace soilunit {

inline constexpr int kExitOk = 0;
inline constexpr int kExitOtherError = 1;       ///< anything not listed below
inline constexpr int kExitInputError = 2;       ///< bad scene file or option value (InputError)
inline constexpr int kExitSimulationError = 3;  ///< the run became unstable (SimulationError)
inline constexpr int kExitOutputError = 4;      ///< a result file could not be written (OutputError)
inline constexpr int kExitLibraryError = 5;     ///< the library database failed (LibraryError)
inline constexpr int kExitEngineError = 6;      ///< another engine failed on a deck (decks::EngineRunError)
inline constexpr int kExitCampaignBusy = 7;     ///< another live process runs the campaign (library::CampaignBusy)
/// The library cannot answer: a request outside what it has sampled
/// (calibrator::CannotSuggest), or a suggestion that missed it on its
/// verification seeds (calibrator::GoalsNotMet).
inline constexpr int kExitCannotAnswer = 8;

/// The exit code of a command's failure (an exception it threw); its
/// message is written to `message` if given ("soilunit: input error: ...").
int exit_code_of(std::exception_ptr failure, std::ostream* message);

/// `soilunit run CONFIG.json [--out DIR] [--threads N]` (cmd_run.cpp).
void register_run_command(CLI::App& app);
/// `soilunit bench ...` (cmd_bench.cpp).
void register_bench_command(CLI::App& app);
/// `soilunit pack ...` and `soilunit triaxial ...` (cmd_lab.cpp).
void register_lab_commands(CLI::App& app);
/// `soilunit shear ...` (cmd_shear.cpp).
void register_shear_command(CLI::App& app);
/// `soilunit study ...` (cmd_study.cpp).
void register_study_command(CLI::App& app);
/// `soilunit calibrate|query|show|export|import-reference ...` (cmd_library.cpp).
void register_library_commands(CLI::App& app);
/// `soilunit assemble ...` (cmd_assemble.cpp).
void register_assemble_command(CLI::App& app);
/// `soilunit geostatic ...` (cmd_geostatic.cpp).
void register_geostatic_command(CLI::App& app);
/// `soilunit crosscheck ...` (cmd_crosscheck.cpp).
void register_crosscheck_command(CLI::App& app);
/// `soilunit fullsize ...` (cmd_fullsize.cpp).
void register_fullsize_command(CLI::App& app);
/// `soilunit suggest ...` (cmd_suggest.cpp).
void register_suggest_command(CLI::App& app);
/// `soilunit convert ...` (cmd_convert.cpp).
void register_convert_command(CLI::App& app);

}  // namespace soilunit
