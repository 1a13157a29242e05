#pragma once
// Errors in user input (scenario files, URDFs, result files, command-line values). They are thrown
// at the boundary, before anything runs, and printed as `FILE:LINE:COLUMN: path.to.key: message`.

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace dcgplan {

struct Diagnostic {
  std::string file;  // empty when the input is not a file
  int line = 0;      // 1-based; 0 when unknown
  int column = 0;    // 1-based; 0 when unknown
  std::string key;   // dotted path of the offending key, e.g. robots[0].start; may be empty
  std::string message;

  // FILE:LINE:COLUMN: key: message (parts that are unknown are left out).
  std::string format() const;
};

// A number for a message: the shortest of up to 6 significant digits (0.55, 1e-09, 2.5).
// Levenshtein distance: the edits from one word to another, for "did you mean" in messages.
std::size_t editDistance(const std::string& a, const std::string& b);

// Where `text` (the contents of `file`) stops being well-formed UTF-8 (no overlong forms, no
// surrogates, nothing above U+10FFFF), as a diagnostic at that byte saying `why` it must be;
// nothing when all of it is.
std::optional<Diagnostic> notUtf8(std::string_view text, const std::string& file, std::string_view why);

std::string formatNumber(double value);

class InputError : public std::runtime_error {
 public:
  explicit InputError(std::vector<Diagnostic> diagnostics);
  explicit InputError(Diagnostic diagnostic);
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

}  // namespace dcgplan
