// What umbra does when things go wrong around it (cli.md): a device that fails (faults
// injected by base/test_faults.h), a SIGINT or SIGTERM during the work, and two processes
// writing the same output at once.
#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "cli_process.h"

namespace {

using namespace cli_test;

constexpr const char* kOldImage = "an image from before";

// Whether the folder holds exactly these files (no temporary left behind).
void expectFiles(const fs::path& folder, std::vector<std::string> expected) {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(folder)) {
        names.push_back(entry.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(names, expected);
}

// --- Device faults: exit 3, one line, no output file and the old one untouched.

struct FaultCase {
    const char* fault;    // UMBRA_TEST_FAULT
    const char* message;  // what the one line says
};

class DeviceFault : public Cli, public ::testing::WithParamInterface<FaultCase> {};

TEST_P(DeviceFault, EndsInExitThreeWithOneLineAndNoImage) {
    write("out.png", kOldImage);
    const Result result = run({"render", "--width", "32", "--height", "24", "-o", "out.png"},
                              std::string("UMBRA_TEST_FAULT=") + GetParam().fault);
    expectOneLineError(result, 3, GetParam().message);
    EXPECT_EQ(readFile(folder_ / "out.png"), kOldImage);
    expectFiles(folder_, {"out.png"});
}

INSTANTIATE_TEST_SUITE_P(
    Cli, DeviceFault,
    ::testing::Values(FaultCase{"device-lost", "the device was lost (VK_ERROR_DEVICE_LOST)"},
                      FaultCase{"out-of-device-memory", "out of device memory"},
                      FaultCase{"fence-never-signals", "did not finish within 1 s (fence time-out)"}),
    [](const auto& info) {
        std::string name = info.param.fault;
        std::replace(name.begin(), name.end(), '-', '_');
        return name;
    });

// --- Interruption: umbra ends by the signal, writes nothing, and leaves the old file.

struct InterruptCase {
    const char* backend;
    int signal;
};

class Interruption : public Cli, public ::testing::WithParamInterface<InterruptCase> {
protected:
    // Starts a render long enough to be still at work when the signal comes, waits until it
    // has loaded and packed the scene (-v prints the BVH line then), then signals it.
    int interruptRender(const InterruptCase& when) {
        Process umbra(folder_, {"render", "-v", "--backend", when.backend, "--width", "640",
                                "--height", "480", "--samples", "256", "-o", "out.png"});
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
        while (readFile(folder_ / "stdout.txt").find("bvh:") == std::string::npos &&
               std::chrono::steady_clock::now() < deadline) {
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        // Past the BVH line the CPU reference renders at once; the GPU path first builds its
        // pipeline (seconds on lavapipe). Either way the signal finds the work under way.
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
        umbra.signal(when.signal);
        return umbra.wait();
    }
};

TEST_P(Interruption, MidRenderEndsBySignalAndLeavesTheOldImage) {
    write("out.png", kOldImage);
    const int status = interruptRender(GetParam());
    ASSERT_TRUE(WIFSIGNALED(status)) << "exit status " << WEXITSTATUS(status) << ": "
                                     << readFile(folder_ / "stderr.txt");
    EXPECT_EQ(WTERMSIG(status), GetParam().signal);
    const std::string name = GetParam().signal == SIGINT ? "SIGINT" : "SIGTERM";
    EXPECT_EQ(readFile(folder_ / "stderr.txt"),
              "umbra: interrupted by " + name + ", no output written\n");
    EXPECT_EQ(readFile(folder_ / "out.png"), kOldImage);
    expectFiles(folder_, {"out.png", "stdout.txt", "stderr.txt"});
}

INSTANTIATE_TEST_SUITE_P(Cli, Interruption,
                         ::testing::Values(InterruptCase{"gpu", SIGINT},
                                           InterruptCase{"gpu", SIGTERM},
                                           InterruptCase{"cpu", SIGINT},
                                           InterruptCase{"cpu", SIGTERM}),
                         [](const auto& info) {
                             return std::string(info.param.backend) +
                                    (info.param.signal == SIGINT ? "_sigint" : "_sigterm");
                         });

// The signal arrives after the image's bytes are written and before the rename.
TEST_F(Cli, SignalWhileTheImageIsWrittenLeavesTheOldImage) {
    for (const char* format : {"png", "ppm", "pfm"}) {
        const std::string out = std::string("out.") + format;
        write(out, kOldImage);
        Process umbra(folder_, {"render", "--backend", "cpu", "--width", "32", "--height", "24",
                                "-o", out},
                      {"UMBRA_TEST_FAULT=signal-while-writing"});
        const int status = umbra.wait();
        ASSERT_TRUE(WIFSIGNALED(status)) << format << ": " << readFile(folder_ / "stderr.txt");
        EXPECT_EQ(WTERMSIG(status), SIGTERM) << format;
        EXPECT_EQ(readFile(folder_ / out), kOldImage) << format;
        expectFiles(folder_, {out, "stdout.txt", "stderr.txt"});
        fs::remove(folder_ / out);
    }
}

// A compare report stopped half-way leaves neither its images nor the folders it made, and
// keeps a folder that was there before.
TEST_F(Cli, SignalWhileTheReportIsWrittenLeavesNoReport) {
    fs::create_directories(folder_ / "kept");
    for (const std::string report : {"new/nested/report", "kept"}) {
        Process umbra(folder_, {"compare", "--width", "16", "--height", "12", "--report", report},
                      {"UMBRA_TEST_FAULT=signal-while-writing"});
        const int status = umbra.wait();
        ASSERT_TRUE(WIFSIGNALED(status)) << report << ": " << readFile(folder_ / "stderr.txt");
        EXPECT_EQ(WTERMSIG(status), SIGTERM) << report;
        expectFiles(folder_, {"kept", "stdout.txt", "stderr.txt"});
        EXPECT_TRUE(fs::is_empty(folder_ / "kept")) << report;
    }
}

// --- Two processes at once.

// Both finish, and the file they both name is one of the two complete images: each writes a
// temporary of its own and renames it into place.
TEST_F(Cli, TwoRendersOfOneNameLeaveOneOfTheTwoImages) {
    const std::vector<std::string> small = {"render", "--width", "64", "--height", "48", "-q"};
    const std::vector<std::string> large = {"render", "--width", "96", "--height", "72", "-q"};
    const auto with = [](std::vector<std::string> args, const std::string& out) {
        args.insert(args.end(), {"-o", out});
        return args;
    };
    {
        Process first(folder_, with(small, "both.ppm"));
        Process second(folder_, with(large, "both.ppm"));
        const int firstStatus = first.wait();
        const int secondStatus = second.wait();
        ASSERT_TRUE(WIFEXITED(firstStatus) && WEXITSTATUS(firstStatus) == 0);
        ASSERT_TRUE(WIFEXITED(secondStatus) && WEXITSTATUS(secondStatus) == 0);
    }
    ASSERT_EQ(run(with(small, "small.ppm")).status, 0);
    ASSERT_EQ(run(with(large, "large.ppm")).status, 0);
    const std::string both = readFile(folder_ / "both.ppm");
    EXPECT_TRUE(both == readFile(folder_ / "small.ppm") || both == readFile(folder_ / "large.ppm"))
        << both.substr(0, 16);
    expectFiles(folder_, {"both.ppm", "small.ppm", "large.ppm"});
}

}  // namespace
