// The datasets hso-bench knows (../shared/data, see its MANIFEST.md): short names for the
// command line and the report, file names, and which ones Lim & Shin used.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/core/volume.h"

namespace hso_bench {

struct BenchDataset {
    const char *short_name;   // engine, bonsai, aneurism, teapot, cthead, lobster, tooth, hydrogen
    const char *file;         // NAME_XxYxZ_TYPE.raw.gz
    bool in_paper;            // one of the paper's datasets (its Table 3)
};

const std::vector<BenchDataset> &bench_datasets();
// By short name or by the file's dataset name (boston_teapot, hydrogen_atom). Null if unknown.
const BenchDataset *find_bench_dataset(const std::string &name);

// Loads data_dir/file (spacing from the tools' dataset table). Throws ToolError.
hso_tools::VolumeFile load_bench_dataset(const std::string &data_dir, const BenchDataset &d);

// The transfer function file tf_dir/SHORT-KIND.tf (KIND: translucent or opaque).
std::string transfer_function_path(const std::string &tf_dir, const BenchDataset &d, const std::string &kind);

// Loads each dataset once for all sections (by short name; throws ToolError).
class DatasetCache {
   public:
    explicit DatasetCache(std::string data_dir) : dir_(std::move(data_dir)) {}
    const hso_tools::VolumeFile &get(const std::string &short_name);

   private:
    std::string dir_;
    std::map<std::string, std::unique_ptr<hso_tools::VolumeFile>> loaded_;
};

}  // namespace hso_bench
