#pragma once
// Subcommands register themselves here, one file each, so the CLI stays a thin list of
// adapters over the core: parse flags, call the core, print, return an exit code.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace trueseams::cli {

/// Adds a subcommand to `app`. The callback it installs stores its exit code in `exitCode`.
using CommandSetup = std::function<void(CLI::App& app, int& exitCode)>;

struct CommandRegistration {
  CommandRegistration(const char* name, CommandSetup setup);
};

std::vector<std::pair<std::string, CommandSetup>>& commandRegistry();

/// Prints "trueseams: <message>" to stderr and returns `code` as int.
int fail(int code, const std::string& message);

}  // namespace trueseams::cli
