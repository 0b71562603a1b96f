#include "cli/commands.h"
#include "errors.h"

namespace umbra::cli {

void addUnavailableCommands(CLI::App& app, std::vector<std::pair<CLI::App*, Command>>& commands) {
    const std::pair<const char*, const char*> unavailable[] = {
        {"compare", "render a scene with both backends and print their agreement"},
        {"bench", "time a scene's frames"},
        {"devices", "list the Vulkan devices"},
    };
    for (const auto& [name, description] : unavailable) {
        CLI::App* subcommand =
            app.add_subcommand(name, std::string(description) + " (not available yet)");
        subcommand->allow_extras();
        const std::string command = name;
        commands.emplace_back(subcommand, [command]() -> int {
            throw DeviceError(command +
                              " needs the Vulkan backend, which is not available in this "
                              "version yet");
        });
    }
}

}  // namespace umbra::cli
