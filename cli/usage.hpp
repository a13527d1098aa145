// Usage errors of the sightline command: CLI11's parse errors turned into one-line messages
// that name the offending subcommand, option or value, with exit status 2 like every other
// error; and validators whose messages show readable bounds.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace sightline {

// A whole number in [min, max] ("--cases: \"0\" is not a whole number from 1 to 10^15").
CLI::Validator whole_number(std::uint64_t min, std::uint64_t max);

// v in decimal, or as 10^k for powers of ten from a million up.
std::string readable_number(std::uint64_t v);

// The message for a parse error; empty for --help and --version (which are not errors).
std::string usage_message(const CLI::App& app, const CLI::ParseError& e);

// Prints --help or --version and returns 0, or prints the usage error and returns 2.
int usage_error(const CLI::App& app, const CLI::ParseError& e);

// The closest of `names` to `word` when it is a plausible typo of it (edit distance at most
// 2, and less than half the word); else empty.
std::string closest_name(const std::string& word, const std::vector<std::string>& names);

}  // namespace sightline
