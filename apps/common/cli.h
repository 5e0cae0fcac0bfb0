#pragma once
/// @file cli.h
/// Command-line helpers shared by the apps.

#include <iostream>
#include <optional>
#include <string>

namespace cosmic::apps {

/// The whole of `text` as an integer, or nothing (empty, trailing characters, out of range).
inline std::optional<long> parse_integer(const std::string& text) {
  std::size_t used = 0;
  long n = 0;
  try {
    n = std::stol(text, &used);
  } catch (...) {
    return std::nullopt;
  }
  if (used == 0 || used != text.size())
    return std::nullopt;
  return n;
}

/// Parses the value of an integer option such as "--threads 2"; prints an error naming the
/// option and returns nothing if the value is not an integer >= min.
inline std::optional<long> integer_option(const std::string& option, const std::string& value,
                                          long min) {
  const auto n = parse_integer(value);
  if (!n || *n < min) {
    std::cerr << "error: " << option << " needs an integer >= " << min << ", got '" << value
              << "'\n";
    return std::nullopt;
  }
  return n;
}

/// The whole of `text` as a number, or nothing (empty, trailing characters, out of range).
inline std::optional<double> parse_number(const std::string& text) {
  std::size_t used = 0;
  double x = 0;
  try {
    x = std::stod(text, &used);
  } catch (...) {
    return std::nullopt;
  }
  if (used == 0 || used != text.size())
    return std::nullopt;
  return x;
}

} // namespace cosmic::apps
