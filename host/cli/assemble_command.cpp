// `umbra assemble OUT PART...` (README "More than one machine"): the parts that `render
// --region` wrote, put together into the full image.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "base/errors.h"
#include "cli/commands.h"
#include "regions/assemble.h"

namespace umbra::cli {

namespace {

struct AssembleOptions {
    std::string output;
    std::vector<std::string> parts;
    bool quiet = false;
};

int runAssemble(const AssembleOptions& options) {
    const std::filesystem::path output = options.output;
    checkOutputFile(output);
    const std::vector<std::filesystem::path> parts(options.parts.begin(), options.parts.end());
    const Assembly assembly = assembleParts(parts, output);
    if (!options.quiet) {
        std::cout << "wrote " << output.string() << " (" << assembly.width << "x" << assembly.height
                  << " from " << parts.size() << (parts.size() == 1 ? " part" : " parts") << ")\n";
    }
    return kExitOk;
}

}  // namespace

Command addAssembleCommand(CLI::App& app) {
    auto options = std::make_shared<AssembleOptions>();
    CLI::App* assemble = app.add_subcommand(
        "assemble", "put the parts of a render split by --region together into the full image");
    assemble
        ->add_option("OUT", options->output,
                     "the full image: .png, .ppm or .pfm (PFM parts make any format, 8-bit "
                     "parts .png or .ppm)")
        ->required();
    assemble
        ->add_option("PART", options->parts,
                     "the parts, each an image with its sidecar PART.json, in any order")
        ->required();
    assemble->add_flag("-q,--quiet", options->quiet, "print nothing but errors");
    return [options] { return runAssemble(*options); };
}

}  // namespace umbra::cli
