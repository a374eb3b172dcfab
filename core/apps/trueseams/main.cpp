// `trueseams`: the command line front end of libtrueseams.
#include <iostream>

#include "command.h"
#include "trueseams/util/error.h"
#include "trueseams/util/memory.h"

namespace trueseams::cli {

std::vector<std::pair<std::string, CommandSetup>>& commandRegistry() {
  static std::vector<std::pair<std::string, CommandSetup>> registry;
  return registry;
}

CommandRegistration::CommandRegistration(const char* name, CommandSetup setup) {
  commandRegistry().emplace_back(name, std::move(setup));
}

int fail(int code, const std::string& message) {
  std::cerr << "trueseams: " << message << "\n";
  return code;
}

}  // namespace trueseams::cli

int main(int argc, char** argv) {
  using namespace trueseams;
  mapLargeBlocks();  // `apply --frames` keeps freed blocks instead (cmd_apply.cpp)
  CLI::App app{"TrueSeams: real seam construction for digital garments (Rodriguez & Cirio 2022)"};
  app.require_subcommand(1);
  int exitCode = 0;
  for (auto& [name, setup] : cli::commandRegistry()) setup(app, exitCode);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : static_cast<int>(ExitCode::BadInput);
  } catch (const ContractError& e) {
    return cli::fail(static_cast<int>(ExitCode::Internal), std::string("internal error: ") + e.what());
  } catch (const std::bad_alloc&) {
    return cli::fail(static_cast<int>(ExitCode::Internal), "out of memory");
  } catch (const std::exception& e) {
    return cli::fail(static_cast<int>(ExitCode::Internal), std::string("internal error: ") + e.what());
  }
  return exitCode;
}
