#include "decks/engine_deck.hpp"

#include <fstream>
#include <set>
#include <stdexcept>

#include "io/staged_dir.hpp"

namespace soilunit::decks {

void write_deck(const EngineDeck& deck, const std::filesystem::path& dir) {
  std::set<std::string> names;
  for (const DeckFile& f : deck.files) names.insert(f.name);
  StagedOutputDir out(dir, [&](const std::string& name) { return names.count(name) > 0; });
  for (const DeckFile& f : deck.files) {
    std::ofstream file(out.file(f.name), std::ios::binary);
    file << f.text;
    if (!file.flush()) throw std::runtime_error("cannot write " + (dir / f.name).string());
  }
  out.commit();
}

}  // namespace soilunit::decks
