#pragma once
// Option values checked with messages that say what was expected, in words (CLI11's own name a
// range up to the largest double), "did you mean" for a mistyped option or command, and the help
// shown without CLI11's "{false}" after the off half of an on/off pair.

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

namespace dcgplan::app {

// A number greater than 0: "expected a number of seconds greater than 0, got '-5'".
CLI::Validator positiveNumber(const std::string& of_what);
// A number of 0 or more: "expected a number of seconds, 0 or more, got '-1'".
CLI::Validator nonNegativeNumber(const std::string& of_what);
// A number within [lo, hi]: "expected a rate in Hz from 1 to 1000, got '0'".
CLI::Validator numberFromTo(double lo, double hi, const std::string& what);
// A whole number of at least `least` ("expected a whole number of threads, at least 1, got '0'").
CLI::Validator wholeNumberAtLeast(long long least, const std::string& of_what);

// The candidate closest to `word` by edit distance, when it is close enough to be a typo of it.
std::optional<std::string> closestTo(const std::string& word, const std::vector<std::string>& candidates);

// "unknown option '--time-limt' (did you mean '--time-limit'?)" for the first argument of
// `extras` that is an option of none of `app`'s chosen subcommands; "" when none is.
std::string unknownOptionMessage(const CLI::App& app, const std::vector<std::string>& extras);

// Before parsing: when the first argument that is not an option names no subcommand, the message
// (with "did you mean" and the list of commands); "" otherwise.
std::string unknownCommandMessage(const CLI::App& app, int argc, const char* const* argv);

class HelpFormatter : public CLI::Formatter {
 public:
  std::string make_option_name(const CLI::Option* option, bool is_positional) const override;
};

}  // namespace dcgplan::app
