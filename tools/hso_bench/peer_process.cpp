#include "peer_process.h"

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "common/core/tool_error.h"

namespace hso_bench {

std::string on_path(const std::string &name) {
    const char *path = std::getenv("PATH");
    std::stringstream dirs(path ? path : "/usr/bin:/bin");
    std::string dir;
    while (std::getline(dirs, dir, ':')) {
        const std::string candidate = (dir.empty() ? "." : dir) + "/" + name;
        if (access(candidate.c_str(), X_OK) == 0) return candidate;
    }
    return "";
}

TempDir::TempDir() {
    char tmpl[] = "/tmp/hso-bench-peer-XXXXXX";
    if (!mkdtemp(tmpl)) throw hso_tools::ToolError("cannot create a temporary directory in /tmp");
    path = tmpl;
}

TempDir::~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
}

void write_text_file(const std::string &path, const std::string &text) {
    std::ofstream f(path);
    f << text;
    if (!f) throw hso_tools::ToolError("cannot write " + path);
}

std::vector<double> json_number_array(const std::string &json, const std::string &key, size_t n,
                                      const std::string &driver) {
    const std::string tag = "\"" + key + "\": [";
    size_t at = 0;
    for (size_t i = 0; i <= n; ++i) {
        at = json.find(tag, at);
        if (at == std::string::npos) throw hso_tools::ToolError(driver + ": no " + key + " in its output");
        at += tag.size();
    }
    std::vector<double> out;
    const size_t end = json.find(']', at);
    std::stringstream items(json.substr(at, end - at));
    std::string item;
    while (std::getline(items, item, ','))
        if (item.find_first_not_of(" ") != std::string::npos) out.push_back(std::strtod(item.c_str(), nullptr));
    return out;
}

double json_number(const std::string &json, const std::string &key) {
    const std::string tag = "\"" + key + "\": ";
    const size_t at = json.find(tag);
    if (at == std::string::npos) return std::numeric_limits<double>::quiet_NaN();
    return std::strtod(json.c_str() + at + tag.size(), nullptr);
}

std::string json_string(const std::string &json, const std::string &key) {
    const std::string tag = "\"" + key + "\": \"";
    const size_t at = json.find(tag);
    if (at == std::string::npos) return "";
    const size_t from = at + tag.size();
    return json.substr(from, json.find('"', from) - from);
}

std::vector<unsigned char> read_driver_file(const std::string &path, size_t bytes, const std::string &driver) {
    std::ifstream in(path, std::ios::binary);
    std::vector<unsigned char> v(bytes);
    in.read(reinterpret_cast<char *>(v.data()), std::streamsize(bytes));
    if (!in || in.gcount() != std::streamsize(bytes))
        throw hso_tools::ToolError(driver + ": its image " + path + " is missing or short");
    return v;
}

}  // namespace hso_bench
