// umbra's entry point: parses the command line (cli.md) and maps errors to exit codes
// (DESIGN.md "Errors"). No rendering logic lives here.
#include <unistd.h>

#include <csignal>
#include <iostream>
#include <new>
#include <optional>
#include <string>

#include "base/errors.h"
#include "base/interruption.h"
#include "cli/commands.h"

namespace {

const std::string kCommands = "render, compare, bench, devices, plan, assemble";
const std::string kNoCommand =
    "no command given; commands: " + kCommands + " (umbra --help for more)";

// cli.md: every error is one line on stderr beginning with "umbra: ".
int fail(int status, std::string message) {
    for (char& c : message) {
        if (c == '\n' || c == '\r') c = ' ';
    }
    std::cerr << "umbra: " << message << '\n';
    return status;
}

// The first SIGINT or SIGTERM asks the work to stop at its next safe point
// (base/interruption.h); a second one ends umbra at once, removing the image being written.
void onInterrupt(int signal) {
    int none = 0;
    if (umbra::interruption::received.compare_exchange_strong(none, signal)) return;
    if (const char* file = umbra::interruption::temporaryFile.load()) ::unlink(file);
    std::signal(signal, SIG_DFL);
    std::raise(signal);
}

void catchInterruptions() {
    struct sigaction action {};
    action.sa_handler = onInterrupt;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;  // the waits and writes in flight carry on until a safe point
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
}

// cli.md: an interrupted umbra ends by the signal itself, so its caller sees 130 or 143.
int endBySignal(const umbra::Interrupted& interrupted) {
    std::cerr << "umbra: " << interrupted.what() << ", no output written\n";
    std::signal(interrupted.signal, SIG_DFL);
    std::raise(interrupted.signal);
    return 128 + interrupted.signal;  // not reached: the default action ends the process
}

}  // namespace

int main(int argc, char** argv) {
    using namespace umbra;

    CLI::App app{"umbra: a Vulkan compute-shader raytracer (Phong shading, shadows)", "umbra"};
    app.set_version_flag("--version", std::string("umbra ") + UMBRA_VERSION);
    app.require_subcommand(1, 1);

    const std::pair<const char*, cli::Command> commands[] = {
        {"render", cli::addRenderCommand(app)},
        {"compare", cli::addCompareCommand(app)},
        {"bench", cli::addBenchCommand(app)},
        {"devices", cli::addDevicesCommand(app)},
        {"plan", cli::addPlanCommand(app)},
        {"assemble", cli::addAssembleCommand(app)},
    };

    // CLI11 would call a misspelt command a missing one; name it instead.
    const auto isCommand = [&app](const std::string& name) {
        return !app.get_subcommands([&](CLI::App* sub) { return sub->check_name(name); }).empty();
    };
    if (argc <= 1) return fail(kExitInput, kNoCommand);
    if (argv[1][0] != '-' && !isCommand(argv[1])) {
        return fail(kExitInput, std::string("unknown command \"") + argv[1] +
                                    "\" (commands: " + kCommands + ")");
    }

    cli::keepUnknownArguments(app);
    std::optional<std::string> usage;
    try {
        app.parse(argc, argv);
    } catch (const CLI::Success& success) {  // --help, --version
        return app.exit(success);
    } catch (const CLI::ParseError& error) {
        usage = error.what();
    }
    // An argument that no command takes is named first: CLI11's own error may blame another.
    if (const std::optional<std::string> unknown = cli::unknownArgument(app)) usage = unknown;
    if (usage) return fail(kExitInput, *usage);

    catchInterruptions();
    try {
        for (const auto& [name, run] : commands) {
            if (app.get_subcommand(name)->parsed()) return run();
        }
        return fail(kExitInput, kNoCommand);
    } catch (const Interrupted& interrupted) {
        return endBySignal(interrupted);
    } catch (const InputError& error) {
        return fail(kExitInput, error.what());
    } catch (const DeviceError& error) {
        return fail(kExitDevice, error.what());
    } catch (const std::bad_alloc&) {
        return fail(kExitInput, "out of memory (is the image or the scene too large?)");
    } catch (const std::exception& error) {
        return fail(kExitDevice, std::string("internal error: ") + error.what());
    }
}
