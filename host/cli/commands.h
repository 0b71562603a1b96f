#pragma once
// The sub-commands of cli.md. Each add* registers its flags on `app` and returns the
// function that runs it once the command line has been parsed; it returns the exit status
// or throws InputError / DeviceError.
#include <functional>

#include <CLI/CLI.hpp>

namespace umbra::cli {

using Command = std::function<int()>;

Command addRenderCommand(CLI::App& app);

// compare, bench and devices need the GPU backend, which is not built yet: they exist so
// that they answer with a clear error rather than "unknown command".
void addUnavailableCommands(CLI::App& app, std::vector<std::pair<CLI::App*, Command>>& commands);

}  // namespace umbra::cli
