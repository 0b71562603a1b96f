#pragma once
// The umbra executable as a process, for the CLI tests: each test runs it in a folder of its
// own and reads what it printed and wrote.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace cli_test {

namespace fs = std::filesystem;

struct Result {
    int status = -1;
    std::string out;
    std::string err;
};

inline std::string readFile(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

inline std::string quote(const std::string& word) {
    std::string quoted = "'";
    for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return quoted + "'";
}

class Cli : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        folder_ = fs::temp_directory_path() /
                  (std::string("umbra-cli-") + info->name() + "-" + std::to_string(getpid()));
        fs::remove_all(folder_);
        fs::create_directories(folder_);
    }
    void TearDown() override { fs::remove_all(folder_); }

    // Runs umbra with `args` in the test's own folder. Under the sanitizers the umbra
    // process is checked for memory errors, not leaks: it cannot keep the Vulkan driver
    // loaded as test_environment.cpp does, so the driver's own leaks would be nameless.
    Result run(const std::vector<std::string>& args, const std::string& environment = "") const {
        std::string command = "cd " + quote(folder_.string()) +
                              " && ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 " + environment +
                              " " + quote(UMBRA_EXECUTABLE);
        for (const std::string& arg : args) command += " " + quote(arg);
        command += " > stdout.txt 2> stderr.txt < /dev/null";
        const int raw = std::system(command.c_str());
        Result result;
        result.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
        result.out = readFile(folder_ / "stdout.txt");
        result.err = readFile(folder_ / "stderr.txt");
        fs::remove(folder_ / "stdout.txt");
        fs::remove(folder_ / "stderr.txt");
        return result;
    }

    fs::path write(const std::string& name, const std::string& text) const {
        std::ofstream(folder_ / name, std::ios::binary) << text;
        return folder_ / name;
    }

    // A copy of the shaders in "shaders", for --shader-dir.
    void copyShaders() const {
        fs::create_directories(folder_ / "shaders");
        for (const auto& entry : fs::directory_iterator(UMBRA_SOURCE_DIR "/shaders")) {
            fs::copy_file(entry.path(), folder_ / "shaders" / entry.path().filename());
        }
    }

    // Shaders in "shaders" that darken every lit colour by half, so that compare disagrees.
    void writeDarkerShaders() const {
        copyShaders();
        std::string comp = readFile(folder_ / "shaders" / "raytrace.comp");
        const std::string from = "return tree.weight * (alpha * lit);";
        ASSERT_NE(comp.find(from), std::string::npos);
        comp.replace(comp.find(from), from.size(), "return tree.weight * (alpha * lit * 0.5);");
        write("shaders/raytrace.comp", comp);
    }

    // The files in the folder, to check that a failure left nothing behind.
    std::vector<std::string> files() const {
        std::vector<std::string> names;
        for (const auto& entry : fs::directory_iterator(folder_)) {
            names.push_back(entry.path().filename().string());
        }
        return names;
    }

    fs::path folder_;
};

inline std::string scenePath(const std::string& name) {
    return std::string(UMBRA_SOURCE_DIR) + "/scenes/" + name;
}

// cli.md: every error is one line on stderr beginning with "umbra: ".
inline void expectOneLineError(const Result& result, int status, const std::string& fragment) {
    EXPECT_EQ(result.status, status) << result.err;
    EXPECT_EQ(result.err.rfind("umbra: ", 0), 0u) << result.err;
    ASSERT_FALSE(result.err.empty());
    EXPECT_EQ(result.err.find('\n'), result.err.size() - 1) << result.err;
    EXPECT_NE(result.err.find(fragment), std::string::npos) << result.err;
}

// umbra started without a shell in `folder`, stdout and stderr to stdout.txt and stderr.txt
// there, so that a test can signal it while it works and see how it ended.
class Process {
public:
    Process(const fs::path& folder, const std::vector<std::string>& args,
            const std::vector<std::string>& environment = {}) {
        std::vector<std::string> words = {UMBRA_EXECUTABLE};
        words.insert(words.end(), args.begin(), args.end());
        std::vector<char*> argv;
        for (std::string& word : words) argv.push_back(word.data());
        argv.push_back(nullptr);
        std::vector<std::string> variables = {"ASAN_OPTIONS=detect_leaks=0:abort_on_error=1"};
        variables.insert(variables.end(), environment.begin(), environment.end());
        for (char** variable = environ; *variable != nullptr; ++variable) {
            variables.emplace_back(*variable);
        }
        std::vector<char*> envp;
        for (std::string& variable : variables) envp.push_back(variable.data());
        envp.push_back(nullptr);
        const std::string directory = folder.string();
        const std::string out = (folder / "stdout.txt").string();
        const std::string err = (folder / "stderr.txt").string();
        pid_ = ::fork();
        if (pid_ == 0) {  // only async-signal-safe calls until execve
            const int flags = O_WRONLY | O_CREAT | O_TRUNC;
            if (::chdir(directory.c_str()) != 0 || ::dup2(::open("/dev/null", O_RDONLY), 0) < 0 ||
                ::dup2(::open(out.c_str(), flags, 0644), 1) < 0 ||
                ::dup2(::open(err.c_str(), flags, 0644), 2) < 0) {
                ::_exit(127);
            }
            ::execve(argv[0], argv.data(), envp.data());
            ::_exit(127);
        }
    }
    Process(const Process&) = delete;
    Process& operator=(const Process&) = delete;
    ~Process() {
        if (pid_ > 0 && !waited_) {
            ::kill(pid_, SIGKILL);
            wait();
        }
    }

    void signal(int number) const { ::kill(pid_, number); }

    // waitpid's status: WIFEXITED / WIFSIGNALED tell how umbra ended.
    int wait() {
        int status = 0;
        while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
        }
        waited_ = true;
        return status;
    }

private:
    pid_t pid_ = -1;
    bool waited_ = false;
};

}  // namespace cli_test
