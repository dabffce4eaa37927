// What the peer drivers (vtk_peer.py, hso-volpack-peer) have in common as child processes: a
// program on PATH, a scratch directory for the scene and images, the few fields of the one JSON
// object a driver prints, and its image files read back whole.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace hso_bench {

// A program on PATH, "" if none.
std::string on_path(const std::string &name);

// A temporary directory in /tmp, removed with everything in it when this goes. Throws ToolError.
struct TempDir {
    std::string path;
    TempDir();
    ~TempDir();
    TempDir(const TempDir &) = delete;
    TempDir &operator=(const TempDir &) = delete;
};

// Writes `text` to path; throws ToolError if it cannot.
void write_text_file(const std::string &path, const std::string &text);

// The numbers of the array after the n-th (0-based) "key" of a driver's JSON, which Python's
// json.dumps and hso_tools::JsonWriter both write as `"key": [1.5, 2.0]`. Throws ToolError
// naming `driver` if there is no such key.
std::vector<double> json_number_array(const std::string &json, const std::string &key, size_t n,
                                      const std::string &driver);
// The number after "key": (NaN if absent) and the string after "key": "..." ("" if absent).
double json_number(const std::string &json, const std::string &key);
std::string json_string(const std::string &json, const std::string &key);

// Exactly `bytes` bytes of the file at path; throws ToolError naming `driver` if it is missing
// or short.
std::vector<unsigned char> read_driver_file(const std::string &path, size_t bytes, const std::string &driver);

}  // namespace hso_bench
