#pragma once
/// @file options.h
/// The command-line parser of every app: flags, integer and text options with one value, and
/// at most one positional argument (the parameter file, usually). Bad arguments throw
/// UsageError naming the argument and the usage; `--help` / `-h` print the usage.
///
///   apps::Options o("dem_biaxial");
///   o.positional("file.prm", &file, "parameter file").flag("--restart", &restart, "...");
///   if (!o.parse(argc, argv)) return 0; // --help
#include "cli.h"

#include <functional>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace cosmic::apps {

struct UsageError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

class Options {
public:
  explicit Options(std::string app) : app_(std::move(app)) {}

  Options& flag(const std::string& name, bool* target, const std::string& help) {
    add(name, "", help, [target](const std::string&) { *target = true; });
    return *this;
  }
  /// An integer >= min (std::stol of the whole value).
  Options& integer(const std::string& name, long* target, long min, const std::string& help) {
    add(name, "N", help, [this, name, target, min](const std::string& v) {
      const auto n = parse_integer(v);
      if (!n || *n < min)
        throw UsageError(name + " needs an integer >= " + std::to_string(min) + ", got '" + v +
                         "'\n" + usage());
      *target = *n;
    });
    return *this;
  }
  Options& text(const std::string& name, std::string* target, const std::string& help,
                const std::string& value_name = "VALUE") {
    add(name, value_name, help, [target](const std::string& v) { *target = v; });
    return *this;
  }
  Options& positional(const std::string& name, std::string* target, const std::string& help) {
    positional_ = {name, "", help, [target](const std::string& v) { *target = v; }};
    has_positional_ = true;
    return *this;
  }

  /// Applies the arguments; false if --help was given (the usage is then on stdout).
  bool parse(int argc, char** argv) const {
    bool positional_seen = false;
    for (int a = 1; a < argc; ++a) {
      const std::string arg = argv[a];
      if (arg == "--help" || arg == "-h") {
        std::cout << usage();
        return false;
      }
      if (!arg.empty() && arg[0] == '-') {
        const Option* o = find(arg);
        if (o == nullptr)
          throw UsageError("unknown option '" + arg + "'\n" + usage());
        if (o->value.empty()) {
          o->apply("");
          continue;
        }
        if (a + 1 >= argc)
          throw UsageError(arg + " needs a value\n" + usage());
        o->apply(argv[++a]);
      } else if (has_positional_ && !positional_seen) {
        positional_.apply(arg);
        positional_seen = true;
      } else {
        throw UsageError("unexpected argument '" + arg + "'\n" + usage());
      }
    }
    return true;
  }

  std::string usage() const {
    std::ostringstream os;
    os << "usage: " << app_;
    if (has_positional_)
      os << " [" << positional_.name << "]";
    for (const Option& o : options_)
      os << " [" << o.name << (o.value.empty() ? "" : " " + o.value) << "]";
    os << '\n';
    if (has_positional_)
      os << "  " << positional_.name << ": " << positional_.help << '\n';
    for (const Option& o : options_)
      os << "  " << o.name << (o.value.empty() ? "" : " " + o.value) << ": " << o.help << '\n';
    os << "  --help: this text\n";
    return os.str();
  }

private:
  struct Option {
    std::string name, value, help;
    std::function<void(const std::string&)> apply;
  };
  void add(const std::string& name, const std::string& value, const std::string& help,
           std::function<void(const std::string&)> apply) {
    options_.push_back({name, value, help, std::move(apply)});
  }
  const Option* find(const std::string& name) const {
    for (const Option& o : options_)
      if (o.name == name)
        return &o;
    return nullptr;
  }

  std::string app_;
  std::vector<Option> options_;
  Option positional_;
  bool has_positional_ = false;
};

} // namespace cosmic::apps
