#pragma once
// Running an `ogns` subcommand in-process from a test, and reading a file it
// wrote.

#include <CLI/CLI.hpp>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "server/command_registry.h"

namespace ogns::test {

// Parses and runs `ogns <args...>` (args.front() is the subcommand) with
// only that subcommand registered; its errors propagate as exceptions.
inline void runOgns(std::vector<std::string> args) {
  CLI::App app{"ogns"};
  app.require_subcommand(1);
  for (const auto& spec : server::commandSpecs())
    if (spec.name == args.front()) spec.setup(app);
  args.insert(args.begin(), "ogns");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  app.parse(static_cast<int>(argv.size()), argv.data());
}

inline std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace ogns::test
