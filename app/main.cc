// heliadapt: multivariable adaptive control design for rotorcraft, from the command line.
#include <iostream>

#include <CLI/CLI.hpp>

#include "app/command.h"
#include "core/version.h"

int main(int argc, char** argv) {
  using namespace heliadapt::app;
  CLI::App app{"heliadapt: trim, linearize, coprime MFD, Bezout and adaptive pole placement for "
               "helicopters and quadrotors"};
  app.set_version_flag("--version", std::string("heliadapt ") + heliadapt::kVersion);
  app.require_subcommand(1);
  int exit_code = kExitOk;
  RegisterInfoCommand(app, &exit_code);
  RegisterTrimCommand(app, &exit_code);
  RegisterLinearizeCommand(app, &exit_code);
  RegisterMfdCommand(app, &exit_code);
  RegisterDesignCommand(app, &exit_code);
  RegisterMarginsCommand(app, &exit_code);
  RegisterScenarioCommands(app, &exit_code);
  RegisterCampaignCommand(app, &exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    const int code = app.exit(error);
    // Wrong command-line usage is bad input (exit 2); --help and --version exit 0.
    return code == 0 ? kExitOk : kExitBadInput;
  }
  return exit_code;
}
