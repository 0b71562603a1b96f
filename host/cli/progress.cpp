#include "cli/progress.h"

#include <unistd.h>

#include <cstdio>

namespace umbra::cli {

namespace {
// Redrawing more often than this only costs time.
constexpr std::chrono::milliseconds kInterval{100};
}  // namespace

std::optional<double> secondsLeft(ProgressPoint first, ProgressPoint now) {
    const double done = now.done - first.done;
    const double seconds = now.seconds - first.seconds;
    if (!(done > 0.0) || !(seconds > 0.0)) return std::nullopt;
    return (1.0 - now.done) * seconds / done;
}

std::string secondsText(double seconds) {
    char text[32];
    std::snprintf(text, sizeof text, seconds < 100.0 ? "%.3g s" : "%.0f s", seconds);
    return text;
}

std::string millisecondsText(double seconds) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f ms", seconds * 1000.0);
    return text;
}

ProgressLine::ProgressLine(std::string label, bool quiet)
    : label_(std::move(label)),
      enabled_(!quiet && ::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      lastShown_(start_) {}

ProgressLine::~ProgressLine() {
    if (shown_) std::fputs("\r\033[K", stderr);
}

std::function<void(double)> ProgressLine::callback() {
    if (!enabled_) return {};
    return [this](double done) { show(done); };
}

void ProgressLine::show(double done) {
    const auto now = std::chrono::steady_clock::now();
    const ProgressPoint point{done, std::chrono::duration<double>(now - start_).count()};
    if (!first_) first_ = point;
    if (now - lastShown_ < kInterval && done < 1.0) return;
    lastShown_ = now;
    std::fprintf(stderr, "\r\033[K%s %3.0f%%", label_.c_str(), 100.0 * done);
    if (const std::optional<double> left = secondsLeft(*first_, point); left && done < 1.0)
        std::fprintf(stderr, ", %.1f s left", *left);
    std::fflush(stderr);
    shown_ = true;
}

}  // namespace umbra::cli
