// Fixed-column fields of LS-DYNA's keyword format (docs/lsdyna_keywords.md):
// integers right-justified, reals right-justified with as many significant
// digits as the width holds, text left-justified. A value that cannot fit
// its field is an error, never a spill into the next one.
#pragma once

#include <string>
#include <vector>

namespace soilunit::decks {

/// An integer right-justified in `width` columns; std::invalid_argument
/// naming `field` if it needs more.
std::string integer_field(long long value, int width, const char* field);

/// A finite real in `width` columns, right-justified, with the most
/// significant digits that fit (exponents without '+' or leading zeros:
/// "1.73436e-4"); std::invalid_argument naming `field` for a value that is
/// not finite or does not fit.
std::string real_field(double value, int width, const char* field);

/// Text left-justified in `width` columns, cut to fit.
std::string text_field(const std::string& text, int width);

/// One field of a card; blank takes LS-DYNA's default.
struct CardField {
  enum Kind { kBlank, kInteger, kReal } kind = kBlank;
  const char* name = "";
  long long integer = 0;
  double real = 0;
};
CardField blank();
CardField integer(const char* name, long long value);
CardField real(const char* name, double value);

/// One data line of `width`-column fields (10, or 8 for element
/// connectivity), trailing blanks dropped, newline-terminated.
std::string card(const std::vector<CardField>& fields, int width = 10);

/// "$#" and the field names right-aligned over their `width`-column fields,
/// as LS-PrePost writes them above a card.
std::string card_header(const std::vector<const char*>& names, int width = 10);

/// One point of a *DEFINE_CURVE: abscissa and ordinate in 20 columns each.
std::string curve_point(double abscissa, double ordinate);

/// IDs eight to a line in 10-column fields (the lists of *SET_..._LIST).
std::string id_lines(const std::vector<long long>& ids, const char* field);

}  // namespace soilunit::decks
