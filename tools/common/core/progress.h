// Progress notes on stderr for phases that take more than a second: quiet for fast work, a
// note (and its duration at the end) for slow work, without the phase having to report in.
#pragma once

#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

namespace hso_tools {

class SlowPhaseNote {
   public:
    explicit SlowPhaseNote(std::string what, bool enabled = true);
    ~SlowPhaseNote();
    SlowPhaseNote(const SlowPhaseNote &) = delete;
    SlowPhaseNote &operator=(const SlowPhaseNote &) = delete;

   private:
    std::string what_;
    std::mutex mutex_;
    std::condition_variable done_cv_;
    bool done_ = false, printed_ = false;
    double start_;
    std::thread watcher_;
};

double seconds_now();

}  // namespace hso_tools
