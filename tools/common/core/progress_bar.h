// A one-line progress bar on stderr for work counted in steps (turntable frames): redrawn in
// place on a terminal, one line per step otherwise, so logs stay readable.
#pragma once

#include <cstdint>
#include <string>

namespace hso_tools {

class ProgressBar {
   public:
    ProgressBar(std::string what, uint32_t total, bool enabled = true);
    // Marks `done` of `total` steps finished.
    void update(uint32_t done);
    // Ends the line (called by the destructor too).
    void finish();
    ~ProgressBar() { finish(); }
    ProgressBar(const ProgressBar &) = delete;
    ProgressBar &operator=(const ProgressBar &) = delete;

   private:
    std::string what_;
    uint32_t total_;
    bool enabled_, terminal_, open_ = false;
};

}  // namespace hso_tools
