#include "librarian/app/lcc_command.h"

#include <algorithm>
#include <iostream>
#include <memory>

#include "librarian/app/cli.h"
#include "librarian/lcc/call_number.h"
#include "librarian/lcc/shelf_key.h"

namespace librarian::app {

int sort_call_numbers(std::istream& in, std::ostream& out, std::ostream& err, bool skip_invalid, lcc::Grammar grammar) {
  struct Entry {
    lcc::CallNumber number;
    std::string text;
  };
  std::vector<Entry> entries;
  std::string line;
  bool any_invalid = false;
  for (std::size_t line_number = 1; std::getline(in, line); ++line_number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    lcc::ParseResult parsed = lcc::parse(line, grammar);
    if (!parsed.ok()) {
      err << "line " << line_number << ": " << parsed.error.reason << " at character " << parsed.error.position + 1
          << " in '" << line << "'\n";
      any_invalid = true;
      continue;
    }
    entries.push_back({std::move(*parsed.value), line});
  }
  std::stable_sort(entries.begin(), entries.end(),
                   [](const Entry& a, const Entry& b) { return lcc::compare(a.number, b.number) < 0; });
  for (const Entry& entry : entries) out << entry.text << '\n';
  return any_invalid && !skip_invalid ? kBadInput : kSuccess;
}

int check_call_numbers(const std::vector<std::string>& codes, std::ostream& out, std::ostream& err,
                       lcc::Grammar grammar) {
  int status = kSuccess;
  for (const std::string& code : codes) {
    const lcc::ParseResult parsed = lcc::parse(code, grammar);
    if (parsed.ok()) {
      out << parsed.value->canonical() << '\n';
    } else {
      err << code << ": error: " << parsed.error.reason << " at character " << parsed.error.position + 1 << '\n';
      status = kBadInput;
    }
  }
  return status;
}

std::function<int()> add_lcc_command(CLI::App& app) {
  CLI::App* lcc = app.add_subcommand(
      "lcc",
      "Library of Congress call numbers: sort, check, key.\n"
      "Every form of LC's shelflisting practice is accepted (maps' dates between cutters, ordinals,\n"
      "work numbers such as op.12 or K.331, ranges such as v.1-2); --strict takes the common form only.");
  lcc->require_subcommand(1);
  auto strict = std::make_shared<bool>(false);
  const auto add_strict = [strict](CLI::App* command) {
    command->add_flag("--strict", *strict,
                      "Accept only the common form: class, up to three cutters, a year, captions such as v.3 or c.2");
  };

  auto skip_invalid = std::make_shared<bool>(false);
  CLI::App* sort = lcc->add_subcommand(
      "sort",
      "Read call numbers from stdin, one a line, and print them in shelf order (stable for equal ones).\n"
      "Invalid lines are reported on stderr as 'line N: <reason>'; exit 2 unless --skip-invalid.");
  sort->add_flag("--skip-invalid", *skip_invalid, "Leave invalid lines out and exit 0");
  add_strict(sort);

  auto codes = std::make_shared<std::vector<std::string>>();
  CLI::App* check =
      lcc->add_subcommand("check", "Print the canonical form of each CODE, or why it is not a call number.");
  check->add_option("CODE", *codes, "Call numbers (quote each one)")->required();
  add_strict(check);

  auto key_code = std::make_shared<std::string>();
  CLI::App* key = lcc->add_subcommand("key", "Print a shelf key of CODE: byte order of keys is shelf order.");
  key->add_option("CODE", *key_code, "A call number (quoted)")->required();
  add_strict(key);

  return [sort, check, key, skip_invalid, codes, key_code, strict]() -> int {
    const lcc::Grammar grammar = *strict ? lcc::Grammar::strict : lcc::Grammar::shelflisting;
    if (sort->parsed()) return sort_call_numbers(std::cin, std::cout, std::cerr, *skip_invalid, grammar);
    if (check->parsed()) return check_call_numbers(*codes, std::cout, std::cerr, grammar);
    if (key->parsed()) {
      std::cout << lcc::shelf_key(lcc::parse_or_throw(*key_code, grammar)) << '\n';
      return kSuccess;
    }
    return kBadInput;
  };
}

}  // namespace librarian::app
