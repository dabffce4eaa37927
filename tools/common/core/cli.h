// Strict command-line parsing: every number is checked for syntax and range, every option for
// a value, so absurd input gets a message instead of a surprise.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/core/tool_error.h"
#include "common/core/volume.h"

namespace hso_tools {

class ArgReader {
   public:
    ArgReader(int argc, char **argv);
    // Next argument, or false at the end.
    bool next(std::string *arg);
    // The value following option `option` (throws UsageError if there is none).
    std::string value(const std::string &option);
    double number(const std::string &option, double lo, double hi);
    uint32_t integer(const std::string &option, uint32_t lo, uint32_t hi);

   private:
    std::vector<std::string> args_;
    size_t at_ = 0;
};

// The options that say how to read a volume, shared by the tools: --dims X Y Z, --type T,
// --spacing X Y Z, --series N|UID. False if `option` is none of them; else its values are read
// from r into *overrides and, when `given` is not null, the option and its values are appended
// to it as typed (hso-view repeats them in the hso-render commands it shows).
bool read_volume_option(ArgReader &r, const std::string &option, VolumeOverrides *overrides,
                        std::vector<std::string> *given = nullptr);

// Parses text as a finite number in [lo, hi]; `what` names it in the error.
double parse_number(const std::string &text, const std::string &what, double lo, double hi);
uint32_t parse_integer(const std::string &text, const std::string &what, uint32_t lo, uint32_t hi);
// Splits "a,b,c" (or "WxH" with sep 'x') into exactly `count` numbers.
std::vector<double> parse_list(const std::string &text, char sep, size_t count,
                               const std::string &what, double lo, double hi);

}  // namespace hso_tools
