// Linked into every test executable: the environment the tests run in, set before main()
// so that running a test binary by hand behaves as under ctest.
#include <dlfcn.h>

#include <cstdlib>
#include <initializer_list>

namespace {

struct TestEnvironment {
    TestEnvironment() {
        // DESIGN.md: tests run on Mesa's lavapipe with the validation layer on. A value
        // already in the environment wins, so another device can be tried by hand.
        setenv("VK_DRIVER_FILES", UMBRA_LAVAPIPE_ICD, 0);
        setenv("VK_ICD_FILENAMES", UMBRA_LAVAPIPE_ICD, 0);
        setenv("UMBRA_VALIDATION", "1", 0);
        // ctest sets the same (tests/CMakeLists.txt); here for a test binary run by hand.
        setenv("UMBRA_CACHE_DIR", UMBRA_TEST_CACHE_DIR, 0);

        // For LeakSanitizer (the asan preset): the Vulkan loader unloads lavapipe and the
        // validation layer with the instance, and what they leaked by then shows up as
        // "<unknown module>", which no suppression can name. Kept loaded, tests/lsan.supp
        // names them; umbra's own leaks are still reported.
        for (const char* library : {"libvulkan_lvp.so", "libVkLayer_khronos_validation.so"}) {
            dlopen(library, RTLD_NOW | RTLD_NODELETE);  // a missing one is no matter here
        }
    }
} testEnvironment;

}  // namespace
