#pragma once
// cli.md: long work shows progress on stderr when stderr is a terminal; --quiet or a pipe
// silences it.
#include <chrono>
#include <functional>
#include <string>

namespace umbra::cli {

class ProgressLine {
public:
    ProgressLine(std::string label, bool quiet);
    ~ProgressLine();  // clears the line

    // For RenderSettings::progress; empty when nothing is to be shown.
    std::function<void(double)> callback();

private:
    void show(double done);

    std::string label_;
    bool enabled_;
    std::chrono::steady_clock::time_point start_;
    std::chrono::steady_clock::time_point lastShown_;
    bool shown_ = false;
};

}  // namespace umbra::cli
