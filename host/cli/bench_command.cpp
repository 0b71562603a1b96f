// `umbra bench` (cli.md) comes with the performance work; until then it says so.
#include "cli/commands.h"
#include "errors.h"

namespace umbra::cli {

Command addBenchCommand(CLI::App& app) {
    CLI::App* bench = app.add_subcommand("bench", "time a scene's frames (not available yet)");
    bench->allow_extras();
    return []() -> int { throw InputError("bench is not available in this version yet"); };
}

}  // namespace umbra::cli
