// Text payloads (NRRD "encoding: text"): whitespace-separated numbers, and "line skip", which
// counts text lines before the data of any encoding.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/core/sample_type.h"
#include "common/zlib/payload_reader.h"

namespace hso_tools {

// Parses exactly `count` numbers from the region (uncompressed) and encodes them as `type` in
// the host's byte order. Throws ToolError for a non-number, a value `type` cannot hold, or
// too few numbers.
std::vector<unsigned char> read_text_samples(const PayloadRegion &region, uint64_t count, SampleType type);

// The offset just past `lines` newlines from `offset` (throws if the file ends first).
uint64_t skip_lines(const std::string &path, uint64_t offset, uint64_t lines);

}  // namespace hso_tools
