// Sizes in bytes as people write them: "512MiB", "8GiB", "1.5G", "300000000" (binary units:
// K, M, G, T with or without "iB" or "B" mean powers of 1024), and back into text.
#pragma once

#include <cstdint>
#include <string>

namespace hso_tools {

// Throws UsageError naming `what` for anything else, zero, or more than 2^62 bytes.
uint64_t parse_byte_size(const std::string &text, const std::string &what);

// "1.00 GiB", "256 MiB", "512 bytes": three significant digits in the largest unit that fits.
std::string byte_size_text(uint64_t bytes);

}  // namespace hso_tools
