// docs/lsdyna_keywords.md as a parser: its tables read into card layouts, a
// deck cut into keywords and each data line into the documented columns.
// Shared by the LS-DYNA deck tests; every mismatch is a test failure.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace soilunit::lsdyna_layout {

struct FieldSpec {
  int first = 0, last = 0;  // columns, from 1
  std::string name;
  char kind = '-';  // I, F, A, or - (unused)
};
using Card = std::vector<FieldSpec>;

/// A keyword's cards; from card `repeated` on (if any), that card is written
/// once per item until the next keyword.
struct Keyword {
  std::vector<Card> cards;
  int repeated = -1;
  const Card& card_of_line(std::size_t k) const {
    return repeated >= 0 && k >= std::size_t(repeated) ? cards[std::size_t(repeated)] : cards[k];
  }
};

/// docs/lsdyna_keywords.md: "## *KEYWORD", then "### card N" (or "### card N
/// (repeated)") and its rows "| a-b | NAME | K | ... |".
inline std::map<std::string, Keyword> documented_layout() {
  std::ifstream in(std::string(SOILUNIT_SOURCE_DIR) + "/docs/lsdyna_keywords.md");
  EXPECT_TRUE(in) << "docs/lsdyna_keywords.md";
  std::map<std::string, Keyword> layout;
  std::string keyword;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("## *", 0) == 0) {
      keyword = line.substr(3);
      EXPECT_EQ(layout.count(keyword), 0u) << keyword << " is documented twice";
      layout[keyword];
    } else if (line.rfind("# ", 0) == 0) {
      keyword.clear();
    } else if (line.rfind("### card ", 0) == 0 && !keyword.empty()) {
      Keyword& k = layout[keyword];
      if (line.find("(repeated)") != std::string::npos) k.repeated = int(k.cards.size());
      k.cards.emplace_back();
    } else if (line.rfind("| ", 0) == 0 && !keyword.empty() && !layout[keyword].cards.empty()) {
      std::istringstream row(line);
      std::string bar, columns, name, kind;
      row >> bar >> columns >> bar >> name >> bar >> kind;
      const std::size_t dash = columns.find('-');
      if (dash == std::string::npos || columns == "columns") continue;
      layout[keyword].cards.back().push_back(
          {std::stoi(columns.substr(0, dash)), std::stoi(columns.substr(dash + 1)), name, kind[0]});
    }
  }
  return layout;
}

/// The deck's keywords in order, each with its data lines (comments dropped).
inline std::vector<std::pair<std::string, std::vector<std::string>>> keyword_blocks(const std::string& deck) {
  std::vector<std::pair<std::string, std::vector<std::string>>> blocks;
  std::istringstream in(deck);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("$", 0) == 0) continue;
    if (line.rfind("*", 0) == 0)
      blocks.push_back({line, {}});
    else if (!blocks.empty())
      blocks.back().second.push_back(line);
  }
  return blocks;
}

/// One data line cut by its card: name -> the field's text, trimmed.
/// Fails the test where a field holds something not of its kind or the
/// line runs past the card's last column.
inline std::map<std::string, std::string> cut(const std::string& line, const Card& card, const std::string& keyword) {
  std::map<std::string, std::string> fields;
  EXPECT_LE(line.size(), std::size_t(card.back().last)) << keyword << ": " << line;
  for (const FieldSpec& f : card) {
    std::string text = line.size() >= std::size_t(f.first) ? line.substr(std::size_t(f.first - 1),
                                                                          std::size_t(f.last - f.first + 1))
                                                            : "";
    const std::size_t a = text.find_first_not_of(' '), b = text.find_last_not_of(' ');
    text = a == std::string::npos ? "" : text.substr(a, b - a + 1);
    if (f.kind == '-') {
      EXPECT_EQ(text, "") << keyword << " " << f.name << ": an unused field holds \"" << text << "\"";
    }
    if (!text.empty() && (f.kind == 'I' || f.kind == 'F')) {
      char* end = nullptr;
      if (f.kind == 'I')
        std::strtoll(text.c_str(), &end, 10);
      else
        std::strtod(text.c_str(), &end);
      EXPECT_EQ(*end, '\0') << keyword << " " << f.name << " (columns " << f.first << "-" << f.last << "): \"" << text
                            << "\" is not " << (f.kind == 'I' ? "an integer" : "a real");
    }
    fields[f.name] = text;
  }
  return fields;
}

inline double real_of(const std::map<std::string, std::string>& f, const std::string& name) {
  EXPECT_FALSE(f.at(name).empty()) << name << " is blank";
  return std::strtod(f.at(name).c_str(), nullptr);
}
inline long long integer_of(const std::map<std::string, std::string>& f, const std::string& name) {
  EXPECT_FALSE(f.at(name).empty()) << name << " is blank";
  return std::strtoll(f.at(name).c_str(), nullptr, 10);
}

// Ten columns hold at least 5 significant digits of a positive real (the
// worst case "d.dddde-XX"): relative error <= 5e-5. Sixteen hold at least 10
// even when negative: 5e-10 of the value.
constexpr double k10ColumnTolerance = 5e-5;
constexpr double k16ColumnTolerance = 5e-10;
// Twenty (a curve point) hold at least 13 even as "-d.ddd...e-XXX": 5e-13.
constexpr double k20ColumnTolerance = 5e-13;

}  // namespace soilunit::lsdyna_layout
