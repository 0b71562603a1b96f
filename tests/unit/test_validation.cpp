// DESIGN.md "Validation": with the layer on, any message it reports makes umbra fail.
#include <gtest/gtest.h>

#include "base/errors.h"
#include "vulkan/context.h"

namespace umbra {
namespace {

TEST(Validation, AMessageFromTheLayerIsADeviceError) {
    vulkan::Context context(std::nullopt, /*validation=*/true);
    EXPECT_NO_THROW(context.checkValidation());
    // VUID-VkBufferCreateInfo-size-00912: a buffer of size 0 is invalid usage.
    try {
        const vk::raii::Buffer buffer(
            context.device,
            vk::BufferCreateInfo({}, 0, vk::BufferUsageFlagBits::eStorageBuffer));
    } catch (const vk::SystemError&) {
        // The driver may refuse it too; the layer has spoken either way.
    }
    try {
        context.checkValidation();
        FAIL() << "the layer's message was not counted";
    } catch (const DeviceError& error) {
        EXPECT_NE(std::string(error.what()).find("VUID-VkBufferCreateInfo-size"),
                  std::string::npos)
            << error.what();
    }
}

}  // namespace
}  // namespace umbra
