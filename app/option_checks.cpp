// Option checks with messages in words, and "did you mean".
#include "option_checks.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>

#include "dcgplan/core/error.hpp"

namespace dcgplan::app {

namespace {

// The number `text` reads as, when all of it is one (and finite).
std::optional<double> numberIn(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text.c_str(), &end);
  if (*end != '\0' || errno == ERANGE || !std::isfinite(value)) return std::nullopt;
  return value;
}

CLI::Validator numberCheck(const std::string& expected, const std::function<bool(double)>& accepts) {
  return CLI::Validator(
      [expected, accepts](std::string& value) {
        const std::optional<double> number = numberIn(value);
        return number && accepts(*number) ? std::string() : "expected " + expected + ", got '" + value + "'";
      },
      "");
}

// Every name an option of `app` answers to: --long (and --no-long), -s.
void optionNames(const CLI::App& app, std::vector<std::string>& names) {
  for (const CLI::Option* option : app.get_options()) {
    for (const std::string& name : option->get_lnames()) names.push_back("--" + name);
    for (const std::string& name : option->get_snames()) names.push_back("-" + name);
  }
}

}  // namespace

CLI::Validator positiveNumber(const std::string& of_what) {
  return numberCheck("a number " + of_what + " greater than 0", [](double v) { return v > 0; });
}

CLI::Validator nonNegativeNumber(const std::string& of_what) {
  return numberCheck("a number " + of_what + ", 0 or more", [](double v) { return v >= 0; });
}

CLI::Validator numberFromTo(double lo, double hi, const std::string& what) {
  return numberCheck(what + " from " + formatNumber(lo) + " to " + formatNumber(hi),
                     [lo, hi](double v) { return v >= lo && v <= hi; });
}

CLI::Validator wholeNumberAtLeast(long long least, const std::string& of_what) {
  return CLI::Validator(
      [least, of_what](std::string& value) {
        const bool digits =
            !value.empty() && value.find_first_not_of("0123456789") == std::string::npos && value.size() < 19;
        return digits && std::stoll(value) >= least ? std::string()
                                                    : "expected a whole number " + of_what + ", at least " +
                                                          std::to_string(least) + ", got '" + value + "'";
      },
      "");
}

std::optional<std::string> closestTo(const std::string& word, const std::vector<std::string>& candidates) {
  std::optional<std::string> best;
  std::size_t best_distance = 0;
  for (const std::string& c : candidates) {
    const std::size_t d = editDistance(word, c);
    if (!best || d < best_distance) best = c, best_distance = d;
  }
  // A typo: a third of the word at most (at least one edit, at most three).
  const std::size_t allowed = std::clamp<std::size_t>(word.size() / 3, 1, 3);
  if (best && best_distance <= allowed) return best;
  return std::nullopt;
}

std::string unknownOptionMessage(const CLI::App& app, const std::vector<std::string>& extras) {
  // The deepest subcommand chosen: its options and its parents' (--log-level).
  const CLI::App* chosen = &app;
  while (!chosen->get_subcommands().empty()) chosen = chosen->get_subcommands().front();
  std::vector<std::string> names;
  for (const CLI::App* a = chosen; a != nullptr; a = a->get_parent()) optionNames(*a, names);
  for (const std::string& extra : extras) {
    if (extra.size() < 2 || extra[0] != '-' || numberIn(extra)) continue;
    const std::string name = extra.substr(0, extra.find('='));
    std::string message =
        "dcgplan" + (chosen == &app ? std::string() : " " + chosen->get_name()) + ": unknown option '" + name + "'";
    if (const std::optional<std::string> close = closestTo(name, names)) message += " (did you mean '" + *close + "'?)";
    return message + "; see --help";
  }
  return "";
}

std::string unknownCommandMessage(const CLI::App& app, int argc, const char* const* argv) {
  std::vector<std::string> commands;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    commands.push_back(sub->get_name());
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.empty() || word[0] == '-') {
      if (word == "--log-level") ++i;  // its value is not a command
      continue;
    }
    if (std::find(commands.begin(), commands.end(), word) != commands.end()) return "";
    // Words a user may try for a command of another name.
    static const std::map<std::string, std::string> kSynonyms = {{"plan", "run"},     {"solve", "run"},
                                                                 {"check", "verify"}, {"show", "view"},
                                                                 {"summary", "info"}, {"replay", "simulate"}};
    std::optional<std::string> close = closestTo(word, commands);
    if (const auto synonym = kSynonyms.find(word); !close && synonym != kSynonyms.end()) close = synonym->second;
    std::string message = "dcgplan: unknown command '" + word + "'";
    if (close) message += " (did you mean '" + *close + "'?)";
    message += "; the commands are";
    for (std::size_t c = 0; c < commands.size(); ++c) message += (c ? ", " : " ") + commands[c];
    return message + " (dcgplan --help)";
  }
  return "";
}

std::string HelpFormatter::make_option_name(const CLI::Option* option, bool is_positional) const {
  std::string name = CLI::Formatter::make_option_name(option, is_positional);
  // "--fail-fast,--no-fail-fast{false}": the pair's off half needs no value shown.
  for (std::size_t open; (open = name.find('{')) != std::string::npos;) {
    const std::size_t close = name.find('}', open);
    if (close == std::string::npos) break;
    name.erase(open, close - open + 1);
  }
  return name;
}

}  // namespace dcgplan::app
