#include "datasets_bench.h"

#include "common/core/progress.h"
#include "common/core/tool_error.h"
#include "common/zlib/volume_file.h"

namespace hso_bench {

const std::vector<BenchDataset> &bench_datasets() {
    static const std::vector<BenchDataset> list = {
        {"engine", "engine_256x256x128_uint8.raw.gz", true},
        {"bonsai", "bonsai_256x256x256_uint8.raw.gz", true},
        {"aneurism", "aneurism_256x256x256_uint8.raw.gz", true},
        {"teapot", "boston_teapot_256x256x178_uint8.raw.gz", true},
        {"cthead", "cthead_256x256x113_uint16.raw.gz", true},
        {"lobster", "lobster_301x324x56_uint8.raw.gz", false},
        {"tooth", "tooth_103x94x161_uint8.raw.gz", false},
        {"hydrogen", "hydrogen_atom_128x128x128_uint8.raw.gz", false},
    };
    return list;
}

const BenchDataset *find_bench_dataset(const std::string &name) {
    for (const BenchDataset &d : bench_datasets()) {
        const std::string file = d.file;
        if (name == d.short_name || name + "_" == file.substr(0, name.size() + 1)) return &d;
    }
    return nullptr;
}

hso_tools::VolumeFile load_bench_dataset(const std::string &data_dir, const BenchDataset &d) {
    return hso_tools::load_volume(data_dir + "/" + d.file, hso_tools::VolumeOverrides{});
}

std::string transfer_function_path(const std::string &tf_dir, const BenchDataset &d, const std::string &kind) {
    return tf_dir + "/" + d.short_name + "-" + kind + ".tf";
}

const hso_tools::VolumeFile &DatasetCache::get(const std::string &short_name) {
    auto it = loaded_.find(short_name);
    if (it != loaded_.end()) return *it->second;
    const BenchDataset *d = find_bench_dataset(short_name);
    if (!d) throw hso_tools::ToolError("unknown dataset " + short_name);
    hso_tools::SlowPhaseNote note(std::string("loading ") + d->file);
    auto v = std::make_unique<hso_tools::VolumeFile>(load_bench_dataset(dir_, *d));
    return *(loaded_[short_name] = std::move(v));
}

}  // namespace hso_bench
