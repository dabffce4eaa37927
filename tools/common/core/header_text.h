// Small text helpers shared by the header parsers (NRRD, MetaImage): trimming, splitting,
// strict number parsing and path joining. Strict means the whole word must be the number, so
// "12abc" or "1e999" is an error rather than 12 or infinity.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hso_tools {

std::string trim(const std::string &s);
std::string lower(std::string s);
std::vector<std::string> split_words(const std::string &s);
bool ends_with_ci(const std::string &s, const std::string &suffix);

bool parse_int64(const std::string &word, int64_t *out);
bool parse_finite(const std::string &word, double *out);

// The directory part of a path ("" for a bare file name), and `file` relative to it
// (an absolute `file` stays as it is).
std::string directory_of(const std::string &path);
std::string path_relative_to(const std::string &directory, const std::string &file);
// The file name without its directory.
std::string file_name_of(const std::string &path);

// Up to max_bytes from the start of a regular file (throws ToolError if it cannot be opened or
// is not a regular file); `file_size`, if given, gets the size of the file that was read.
std::string read_file_prefix(const std::string &path, size_t max_bytes, uint64_t *file_size = nullptr);
// The same, read in growing pieces (4 KiB, 8 KiB, ...) that stop once complete(text) says the
// header has ended, so a header is read without the voxels after it (a box read reads only its
// own). complete() must only look at whole lines, so that stopping early changes nothing.
std::string read_file_prefix(const std::string &path, size_t max_bytes, uint64_t *file_size,
                             bool (*complete)(const std::string &text));

// A header size or count bounded by the engine's axis limit, with a message naming `what`.
uint32_t checked_dim(int64_t value, const std::string &what);

}  // namespace hso_tools
