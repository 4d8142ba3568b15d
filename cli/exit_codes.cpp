#include <exception>
#include <ostream>

#include "campaign.hpp"
#include "commands.hpp"
#include "core/error.hpp"
#include "decks/engine_triaxial.hpp"
#include "io/output.hpp"
#include "library.hpp"
#include "mpi_campaign.hpp"
#include "suggest.hpp"

namespace soilunit {

int exit_code_of(std::exception_ptr failure, std::ostream* message) {
  auto say = [&](const char* kind, const std::exception& e, int code) {
    if (message) *message << "soilunit: " << kind << e.what() << '\n';
    return code;
  };
  try {
    std::rethrow_exception(failure);
  } catch (const RankStopped& e) {
    return e.exit_code();  // rank 0 gave the message
  } catch (const InputError& e) {
    return say("input error: ", e, kExitInputError);
  } catch (const SimulationError& e) {
    return say("simulation error: ", e, kExitSimulationError);
  } catch (const OutputError& e) {
    return say("output error: ", e, kExitOutputError);
  } catch (const library::CampaignBusy& e) {
    return say("campaign busy: ", e, kExitCampaignBusy);
  } catch (const calibrator::CannotSuggest& e) {
    return say("the library cannot answer: ", e, kExitCannotAnswer);
  } catch (const calibrator::GoalsNotMet& e) {
    return say("the suggestion missed the request: ", e, kExitCannotAnswer);
  } catch (const library::LibraryError& e) {
    return say("library error: ", e, kExitLibraryError);
  } catch (const decks::EngineRunError& e) {
    return say("engine error: ", e, kExitEngineError);
  } catch (const std::exception& e) {
    return say("error: ", e, kExitOtherError);
  } catch (...) {
    if (message) *message << "soilunit: error: unknown\n";
    return kExitOtherError;
  }
}

}  // namespace soilunit
