#pragma once
// Shared by the fuzz targets (tests/fuzz). For any input an entry point must either return or
// throw dcgplan::InputError whose diagnostics say where and what; anything else (another
// exception, a crash, a sanitizer report) is a finding. A finding aborts, so that libFuzzer saves
// the input and the replay test fails.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>
#include <typeinfo>

#include "dcgplan/core/error.hpp"

namespace dcgplan::fuzz {

[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz finding: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

inline std::string_view text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Runs `body`; an InputError must carry diagnostics, each accepted by `check` (which calls
// finding() otherwise). Any other exception escaping is a finding: dcgplan would report it as an
// internal error (exit 1) or terminate, instead of naming the bad input with exit code 2.
template <class Body, class Check>
void expectOnlyInputErrors(Body&& body, Check&& check) {
  try {
    body();
  } catch (const InputError& e) {
    if (e.diagnostics().empty()) finding("InputError without diagnostics");
    for (const Diagnostic& d : e.diagnostics()) {
      if (d.message.empty()) finding("a diagnostic without a message: '" + d.format() + "'");
      check(d);
    }
  } catch (const std::exception& e) {
    finding(std::string("not an InputError: ") + typeid(e).name() + ": " + e.what());
  } catch (...) {
    finding("an exception not derived from std::exception escaped");
  }
}

}  // namespace dcgplan::fuzz
