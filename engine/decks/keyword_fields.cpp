#include "decks/keyword_fields.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace soilunit::decks {
namespace {

/// "1.5e-04" -> "1.5e-4", "1e+20" -> "1e20": Fortran-style readers take both,
/// and every column saved is a digit kept.
std::string compact_exponent(std::string s) {
  const std::size_t e = s.find('e');
  if (e == std::string::npos) return s;
  std::string mantissa = s.substr(0, e), exponent = s.substr(e + 1);
  std::string sign;
  if (!exponent.empty() && (exponent[0] == '+' || exponent[0] == '-')) {
    if (exponent[0] == '-') sign = "-";
    exponent.erase(0, 1);
  }
  while (exponent.size() > 1 && exponent[0] == '0') exponent.erase(0, 1);
  return mantissa + "e" + sign + exponent;
}

std::string right_justified(const std::string& s, int width) {
  return std::string(std::size_t(width) - s.size(), ' ') + s;
}

}  // namespace

std::string integer_field(long long value, int width, const char* field) {
  const std::string s = std::to_string(value);
  if (int(s.size()) > width)
    throw std::invalid_argument(std::string("LS-DYNA field ") + field + ": " + s + " does not fit its " +
                                std::to_string(width) + " columns");
  return right_justified(s, width);
}

std::string real_field(double value, int width, const char* field) {
  if (!std::isfinite(value))
    throw std::invalid_argument(std::string("LS-DYNA field ") + field + ": " + std::to_string(value) +
                                " is not a finite number");
  char b[64];
  // The text of `digits` significant digits: plain or scientific, the shorter.
  auto written = [&](int digits) {
    std::snprintf(b, sizeof b, "%.*g", digits, value);
    std::string plain = compact_exponent(b);
    // A real keeps its decimal point where there is room ("7" -> "7.").
    if (plain.find_first_of(".e") == std::string::npos && int(plain.size()) < width) plain += '.';
    std::snprintf(b, sizeof b, "%.*e", digits - 1, value);
    const std::string scientific = compact_exponent(b);
    return plain.size() <= scientific.size() ? plain : scientific;
  };
  for (int digits = 17; digits >= 1; --digits) {
    const std::string best = written(digits);
    if (int(best.size()) > width) continue;
    // The shortest text that reads back as the same number ("172400000." ->
    // "1.724e8"): the same value, and a blank between fields more often.
    const double same = std::strtod(best.c_str(), nullptr);
    for (int fewer = 1; fewer < digits; ++fewer) {
      const std::string shorter = written(fewer);
      if (shorter.size() < best.size() && std::strtod(shorter.c_str(), nullptr) == same)
        return right_justified(shorter, width);
    }
    return right_justified(best, width);
  }
  throw std::invalid_argument(std::string("LS-DYNA field ") + field + ": " + std::to_string(value) +
                              " does not fit its " + std::to_string(width) + " columns");
}

std::string text_field(const std::string& text, int width) {
  std::string s = text.substr(0, std::size_t(width));
  return s + std::string(std::size_t(width) - s.size(), ' ');
}

CardField blank() { return {}; }
CardField integer(const char* name, long long value) { return {CardField::kInteger, name, value, 0}; }
CardField real(const char* name, double value) { return {CardField::kReal, name, 0, value}; }

std::string card(const std::vector<CardField>& fields, int width) {
  std::string line;
  for (const CardField& f : fields) {
    switch (f.kind) {
      case CardField::kBlank: line += std::string(std::size_t(width), ' '); break;
      case CardField::kInteger: line += integer_field(f.integer, width, f.name); break;
      case CardField::kReal: line += real_field(f.real, width, f.name); break;
    }
  }
  while (!line.empty() && line.back() == ' ') line.pop_back();
  return line + "\n";
}

std::string card_header(const std::vector<const char*>& names, int width) {
  std::string line = "$#";
  for (std::size_t k = 0; k < names.size(); ++k) {
    const std::string name = names[k];
    const std::size_t w = std::size_t(k == 0 ? width - 2 : width);
    line += std::string(w > name.size() ? w - name.size() : 0, ' ') + name;
  }
  return line + "\n";
}

std::string curve_point(double abscissa, double ordinate) {
  return real_field(abscissa, 20, "A1") + real_field(ordinate, 20, "O1") + "\n";
}

std::string id_lines(const std::vector<long long>& ids, const char* field) {
  std::string out;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    out += integer_field(ids[k], 10, field);
    if (k % 8 == 7 || k + 1 == ids.size()) out += "\n";
  }
  return out;
}

}  // namespace soilunit::decks
