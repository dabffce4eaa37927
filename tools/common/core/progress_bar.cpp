#include "common/core/progress_bar.h"

#include <unistd.h>

#include <cstdio>

namespace hso_tools {

ProgressBar::ProgressBar(std::string what, uint32_t total, bool enabled)
    : what_(std::move(what)), total_(total ? total : 1), enabled_(enabled), terminal_(isatty(2) != 0) {}

void ProgressBar::update(uint32_t done) {
    if (!enabled_) return;
    const int width = 30;
    const int filled = int(uint64_t(width) * done / total_);
    std::fprintf(stderr, "%s%s [%.*s%*s] %u/%u%s", terminal_ ? "\r" : "", what_.c_str(), filled,
                 "##############################", width - filled, "", done, total_, terminal_ ? "" : "\n");
    std::fflush(stderr);
    open_ = terminal_;
}

void ProgressBar::finish() {
    if (open_) std::fputc('\n', stderr);
    open_ = false;
}

}  // namespace hso_tools
