#include "librarian/lcc/ocr_repair.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <queue>
#include <string_view>

namespace librarian::lcc {
namespace {

struct Option {
  char character;
  double cost;
};

// pairs an OCR engine mixes up on label fonts, and how much likelier the first two are
struct Confusion {
  char a;
  char b;
  double cost_factor;
};
constexpr Confusion kConfusions[] = {{'1', 'I', 0.5}, {'0', 'O', 0.5}, {'1', 'l', 1.0}, {'0', 'D', 1.0},
                                     {'5', 'S', 1.0}, {'8', 'B', 1.0}, {'2', 'Z', 1.0}, {'6', 'G', 1.0},
                                     {'4', 'A', 1.0}, {'7', 'T', 1.0}};

bool unreadable(char c) { return c == '_' || c == '?'; }

std::vector<Option> options_at(std::string_view read, std::size_t i,
                               const std::vector<std::vector<CharacterChoice>>& choices,
                               const RepairOptions& settings) {
  std::vector<Option> options;
  if (i < choices.size() && !choices[i].empty()) {
    for (const CharacterChoice& choice : choices[i]) {
      if (choice.probability > 0.0 && !unreadable(choice.character)) {
        options.push_back({choice.character, -std::log(std::min(choice.probability, 1.0))});
      }
    }
    if (!options.empty()) return options;
  }
  const char c = read[i];
  if (unreadable(c)) {
    // what the neighbours are says what the character can be: after a period a cutter
    // letter, next to digits a digit, next to letters a letter; anything when nothing tells
    const auto known = [&](std::size_t j) { return j < read.size() && !unreadable(read[j]) ? read[j] : '\0'; };
    const char before = i > 0 ? known(i - 1) : '\0', after = known(i + 1);
    // a neighbour that is itself a likely misread digit (I for 1, O for 0, ...) counts as one
    const auto digit = [](char x) {
      return (x >= '0' && x <= '9') || std::string_view("IlOSBZ").find(x) != std::string_view::npos;
    };
    const auto letter = [](char x) { return (x >= 'A' && x <= 'Z') || (x >= 'a' && x <= 'z'); };
    const bool letters = before == '.' || letter(before) || letter(after) || (!digit(before) && !digit(after));
    const bool digits = before != '.' && (digit(before) || digit(after) || !letter(before));
    if (digits) {
      for (char d = '0'; d <= '9'; ++d) options.push_back({d, settings.unknown_cost});
    }
    if (letters) {
      for (char l = 'A'; l <= 'Z'; ++l) options.push_back({l, settings.unknown_cost});
    }
    if (before != '.' && after != '.') options.push_back({'.', settings.unknown_cost});
    return options;
  }
  options.push_back({c, 0.0});
  for (const Confusion& confusion : kConfusions) {
    if (c == confusion.a) options.push_back({confusion.b, settings.confusion_cost * confusion.cost_factor});
    if (c == confusion.b) options.push_back({confusion.a, settings.confusion_cost * confusion.cost_factor});
  }
  return options;
}

// the largest number of each thematic catalogue (Koechel, Burghauser, Deutsch, Schmieder's
// BWV and S.); beyond it a work number is more likely a misread
long last_work_number(const std::string& word) {
  if (word == "k") return 626;
  if (word == "b") return 206;
  if (word == "d") return 998;
  if (word == "bwv" || word == "s") return 1128;
  return std::numeric_limits<long>::max();
}

// labels print a period or a space before a cutter; a letter glued to the digits before it
// ("2I1") is more likely a misread digit than a cutter; the rarer forms are rare
double plausibility_cost(const CallNumber& number, std::string_view text, const RepairOptions& settings) {
  double cost = parse(text, Grammar::strict).ok() ? 0.0 : settings.rare_form_cost;
  for (const ExtraPart& part : number.extras) {
    if (part.number && *part.number > last_work_number(part.word)) cost += settings.implausible_year_cost;
  }
  const auto date = [&](const std::string& written) {
    if (written.empty()) return;
    const int year = std::stoi(written.substr(0, 4));
    if (year < 1450 || year > 2100) cost += settings.implausible_year_cost;
  };
  date(number.year);
  for (const Cutter& cutter : number.cutters) date(cutter.date);
  for (const ExtraPart& part : number.extras) date(part.date);
  for (std::size_t i = 1; i < text.size(); ++i) {
    if (text[i - 1] >= '0' && text[i - 1] <= '9' && text[i] >= 'A' && text[i] <= 'Z')
      cost += settings.glued_cutter_cost;
  }
  return cost;
}

struct Partial {
  double cost;
  std::string text;
  int changes;
  bool operator>(const Partial& other) const { return cost != other.cost ? cost > other.cost : text > other.text; }
};

}  // namespace

std::vector<RepairCandidate> repair_ocr(std::string_view read, const std::vector<std::vector<CharacterChoice>>& choices,
                                        const RepairOptions& options) {
  if (options.max_candidates == 0) return {};
  std::vector<std::vector<Option>> per_position;
  per_position.reserve(read.size());
  for (std::size_t i = 0; i < read.size(); ++i) per_position.push_back(options_at(read, i, choices, options));

  // uniform-cost search over the characters: readings come out cheapest first
  std::priority_queue<Partial, std::vector<Partial>, std::greater<>> frontier;
  frontier.push({0.0, "", 0});
  std::map<std::string, RepairCandidate> found;  // by canonical form
  std::size_t expansions = 0;
  double cutoff = std::numeric_limits<double>::infinity();
  while (!frontier.empty() && expansions < options.max_expansions) {
    Partial partial = frontier.top();
    frontier.pop();
    // every complete candidate cheaper than this one is known: stop once enough are
    if (found.size() >= options.max_candidates && partial.cost > cutoff) break;
    if (partial.text.size() == read.size()) {
      const ParseResult parsed = parse(partial.text);
      if (!parsed.ok()) continue;
      RepairCandidate candidate{*parsed.value, partial.text,
                                partial.cost + plausibility_cost(*parsed.value, partial.text, options),
                                partial.changes};
      const std::string key = candidate.number.canonical();
      const auto existing = found.find(key);
      if (existing == found.end() || candidate.cost < existing->second.cost) found[key] = std::move(candidate);
      if (found.size() >= options.max_candidates) {
        // a candidate's cost is its reading's plus penalties, never less: once a reading
        // costs more than the max_candidates-th cheapest candidate found, none to come can
        // rank among them
        std::vector<double> costs;
        for (const auto& [text, found_candidate] : found) costs.push_back(found_candidate.cost);
        std::nth_element(costs.begin(), costs.begin() + static_cast<std::ptrdiff_t>(options.max_candidates - 1),
                         costs.end());
        cutoff = costs[options.max_candidates - 1];
      }
      continue;
    }
    ++expansions;
    const std::size_t i = partial.text.size();
    for (const Option& option : per_position[i]) {
      if (partial.cost + option.cost > options.max_cost) continue;
      frontier.push({partial.cost + option.cost, partial.text + option.character,
                     partial.changes + (option.character != read[i] ? 1 : 0)});
    }
  }
  std::vector<RepairCandidate> ranked;
  for (auto& [key, candidate] : found) ranked.push_back(std::move(candidate));
  std::sort(ranked.begin(), ranked.end(), [](const RepairCandidate& a, const RepairCandidate& b) {
    return a.cost != b.cost ? a.cost < b.cost : a.text < b.text;
  });
  if (ranked.size() > options.max_candidates) ranked.resize(options.max_candidates);
  return ranked;
}

}  // namespace librarian::lcc
