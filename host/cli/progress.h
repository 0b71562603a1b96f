#pragma once
// cli.md: long work shows progress on stderr when stderr is a terminal; --quiet or a pipe
// silences it.
#include <chrono>
#include <functional>
#include <optional>
#include <string>

namespace umbra::cli {

// A moment of some work: the fraction done, and the seconds since any fixed time.
struct ProgressPoint {
    double done = 0.0;
    double seconds = 0.0;
};

// The seconds left at the rate the work went from `first` (its first report) to `now`: what
// came before the first report (loading, compiling, pipeline creation) is not work that the
// rest repeats. None while there is no rate yet (no progress since the first report).
std::optional<double> secondsLeft(ProgressPoint first, ProgressPoint now);

// A duration for people: at most three significant figures, whole seconds from 100 s ("0.0123 s",
// "0.843 s", "1.23 s", "123 s").
std::string secondsText(double seconds);
// A short duration in milliseconds to a tenth ("85.2 ms"), as umbra bench prints them.
std::string millisecondsText(double seconds);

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
    std::optional<ProgressPoint> first_;  // the first report
    bool shown_ = false;
};

}  // namespace umbra::cli
