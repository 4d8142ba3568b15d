// A structured mutator for the input files (issue 23): from a valid seed
// file, one to three edits of the kinds a careless or hostile user makes
// (a key dropped, unknown or doubled; a value of another type; a number
// negated, zeroed, scaled past any range or into 1e308; a string emptied or
// made huge; an array emptied or doubled), and now and then the text itself
// cut short, a byte flipped, a key doubled or a number pushed past a double.
// Deterministic for a seed.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace soilunit::fuzz {

class JsonMutator {
 public:
  explicit JsonMutator(std::uint64_t seed) : rng_(seed) {}

  std::string mutate(const nlohmann::json& seed) {
    nlohmann::json doc = seed;
    const int edits = 1 + int(pick(3));
    for (int k = 0; k < edits; ++k) edit(doc);
    std::string text = doc.dump();
    switch (pick(12)) {
      case 0: text = text.substr(0, pick(text.size() + 1)); break;  // cut short
      case 1:  // a byte flipped
        if (!text.empty()) text[pick(text.size())] = char(pick(256));
        break;
      case 2: {  // a key doubled, which the JSON model cannot hold
        const std::size_t at = text.find("\":");
        if (at != std::string::npos) {
          const std::size_t start = text.rfind('"', at - 1);
          const std::string key = text.substr(start, at - start + 2);
          text.insert(start, key + "1,");
        }
        break;
      }
      case 3: {  // a number past a double, which the JSON model cannot hold either
        const std::size_t digit = text.find_first_of("0123456789", pick(text.size()));
        if (digit != std::string::npos) {
          const std::size_t end = text.find_first_not_of("0123456789.", digit);
          text.insert(end == std::string::npos ? text.size() : end, "e999");
        }
        break;
      }
      default: break;
    }
    return text;
  }

 private:
  std::uint64_t pick(std::uint64_t n) { return n == 0 ? 0 : std::uniform_int_distribution<std::uint64_t>(0, n - 1)(rng_); }

  /// Every node of the document, by JSON pointer.
  static void nodes(const nlohmann::json& j, const nlohmann::json::json_pointer& at,
                    std::vector<nlohmann::json::json_pointer>& out) {
    out.push_back(at);
    if (j.is_object())
      for (const auto& [k, v] : j.items()) nodes(v, at / k, out);
    else if (j.is_array())
      for (std::size_t i = 0; i < j.size(); ++i) nodes(j[i], at / i, out);
  }

  nlohmann::json hostile_value() {
    static const std::vector<nlohmann::json> values = {
        nullptr, true, false, 0, -1, 1, -1e308, 1e308, 4294967297ull, 18446744073709551615ull, 1e-320, 0.5,
        "", "nan", "inf", "-1", std::string(10000, 'x'), nlohmann::json::array(), nlohmann::json::object(),
        nlohmann::json::array({1, 2, 3}), nlohmann::json::array({nullptr}), nlohmann::json::object({{"x", 1}})};
    return values[pick(values.size())];
  }

  void edit(nlohmann::json& doc) {
    std::vector<nlohmann::json::json_pointer> all;
    nodes(doc, nlohmann::json::json_pointer(), all);
    const nlohmann::json::json_pointer at = all[pick(all.size())];
    nlohmann::json& node = doc[at];
    switch (pick(8)) {
      case 0:  // drop it
        if (!at.empty()) {
          nlohmann::json& parent = doc[at.parent_pointer()];
          if (parent.is_object()) parent.erase(at.back());
          else if (parent.is_array() && !parent.empty()) parent.erase(parent.begin() + long(pick(parent.size())));
        }
        break;
      case 1:  // an unknown key beside it
        if (node.is_object()) node["fuzz_unknown"] = 1;
        break;
      case 2:  // another value, of any type
        node = hostile_value();
        break;
      case 3:  // a number pushed around
        if (node.is_number()) {
          const double v = node.get<double>();
          const double scaled[] = {-v, 0.0, v * 1e30, v * 1e-30, v + 1, v * 1000, 1e308};
          node = scaled[pick(7)];
        }
        break;
      case 4:  // an array emptied or doubled
        if (node.is_array()) {
          if (pick(2) == 0) node = nlohmann::json::array();
          else for (std::size_t i = 0, n = node.size(); i < n; ++i) node.push_back(node[i]);
        }
        break;
      case 5:  // a string changed
        if (node.is_string()) node = pick(2) == 0 ? std::string() : node.get<std::string>() + "_fuzz";
        break;
      case 6:  // a whole number made fractional or huge
        if (node.is_number_integer()) node = pick(2) == 0 ? node.get<double>() + 0.5 : 1e15;
        break;
      default:  // a subtree swapped for another node of the document
        node = doc[all[pick(all.size())]];
        break;
    }
  }

  std::mt19937_64 rng_;
};

}  // namespace soilunit::fuzz
