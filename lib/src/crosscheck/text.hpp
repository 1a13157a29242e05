#pragma once
// printf-style formatting of the report's messages.

#include <string>

namespace dcgplan::crosscheck {

__attribute__((format(printf, 1, 2))) std::string formatText(const char* pattern, ...);

}  // namespace dcgplan::crosscheck
