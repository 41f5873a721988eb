// Commands whose stage is not built yet: they keep the CLI contract (help, options, a report)
// and say which issue brings them, exiting 1.
#include "app/command.h"

namespace heliadapt::app {

void RegisterPendingCommand(CLI::App& app, int* exit_code, const std::string& name,
                            const std::string& help, const std::string& issue) {
  CLI::App* command = app.add_subcommand(name, help + " [not built yet: " + issue + "]");
  CommonOptions& options = AddCommonOptions(*command, false);
  command->callback([=, &options] {
    *exit_code = RunCommand(name, options, [&](const CommandContext&, nlohmann::json&) -> std::string {
      throw std::runtime_error("'" + name + "' is not built yet (" + issue + ")");
    });
  });
}

}  // namespace heliadapt::app
