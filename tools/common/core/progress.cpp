#include "common/core/progress.h"

#include <chrono>
#include <cstdio>

namespace hso_tools {

double seconds_now() {
    using namespace std::chrono;
    return duration<double>(steady_clock::now().time_since_epoch()).count();
}

SlowPhaseNote::SlowPhaseNote(std::string what, bool enabled) : what_(std::move(what)), start_(seconds_now()) {
    if (!enabled) {
        done_ = true;
        return;
    }
    watcher_ = std::thread([this] {
        std::unique_lock<std::mutex> lock(mutex_);
        if (!done_cv_.wait_for(lock, std::chrono::seconds(1), [this] { return done_; })) {
            std::fprintf(stderr, "hso: %s ...\n", what_.c_str());
            printed_ = true;
        }
    });
}

SlowPhaseNote::~SlowPhaseNote() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        done_ = true;
    }
    done_cv_.notify_all();
    if (watcher_.joinable()) watcher_.join();
    if (printed_) std::fprintf(stderr, "hso: %s done in %.1f s\n", what_.c_str(), seconds_now() - start_);
}

}  // namespace hso_tools
