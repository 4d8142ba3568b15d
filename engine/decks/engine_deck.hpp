// A deck: the input files another DEM engine needs to run one soil unit's
// test unattended, as text, and what each run leaves behind for soilunit to
// read back (docs/decks.md). Writing is separate from making: a deck is
// built in memory, then written whole into an output folder or not at all.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace soilunit::decks {

struct DeckFile {
  std::string name;  ///< relative to the deck's folder
  std::string text;
};

/// One run of the engine: its input file, the curve file it writes and the
/// confinement it tests.
struct DeckRun {
  double confining_Pa = 0;
  std::string input;  ///< e.g. "in.triaxial_70000Pa"
  std::string curve;  ///< e.g. "curve_70000Pa.txt"
  std::string log;    ///< e.g. "log_70000Pa.lammps"
};

struct EngineDeck {
  std::string engine;  ///< "lammps"
  std::vector<DeckFile> files;
  std::vector<DeckRun> runs;  ///< empty for a specimen-only deck
};

/// Writes every file of the deck into `dir` (created if missing) through a
/// staging folder: a failure leaves `dir` as it was.
void write_deck(const EngineDeck& deck, const std::filesystem::path& dir);

}  // namespace soilunit::decks
