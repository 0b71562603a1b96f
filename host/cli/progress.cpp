#include "cli/progress.h"

#include <unistd.h>

#include <cstdio>

namespace umbra::cli {

namespace {
// Redrawing more often than this only costs time.
constexpr std::chrono::milliseconds kInterval{100};
}  // namespace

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
    if (now - lastShown_ < kInterval && done < 1.0) return;
    lastShown_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double remaining = done > 0.0 ? elapsed * (1.0 - done) / done : 0.0;
    std::fprintf(stderr, "\r\033[K%s %3.0f%%, %.1f s left", label_.c_str(), 100.0 * done,
                 remaining);
    std::fflush(stderr);
    shown_ = true;
}

}  // namespace umbra::cli
