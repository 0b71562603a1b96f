// `umbra devices` (cli.md): every Vulkan device, numbered as --device counts them.
#include <iostream>

#include "cli/commands.h"
#include "base/errors.h"

namespace umbra::cli {

Command addDevicesCommand(CLI::App& app) {
    app.add_subcommand("devices", "list the Vulkan devices");
    return [] {
        const std::vector<DeviceInfo> devices = listDevices(validationRequestedByEnvironment());
        if (devices.empty()) throw DeviceError("no Vulkan device found");
        for (const DeviceInfo& device : devices) {
            std::cout << device.index << ": " << device.name << " (" << device.type
                      << "), driver " << device.driver << ", Vulkan " << device.apiVersion
                      << "\n";
        }
        return kExitOk;
    };
}

}  // namespace umbra::cli
