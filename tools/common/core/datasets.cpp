// Dataset facts and transfer-function presets. Every preset keeps the dataset's background
// (MANIFEST.md: cthead air at 20-60, tooth at 74-79, lobster resin at ~10, noise below ~32 in
// engine, bonsai and teapot) fully transparent, so empty space stays empty and can be skipped.
#include "common/core/datasets.h"

namespace hso_tools {

// Which way is up, looked at (docs/images/make_images.sh draws them): the bonsai's trunk grows
// along +y and the teapot's lid faces -y (seen from +z: spout left, handle right); cthead's z runs
// from the top of the skull to the neck and its face looks towards -y. The others stand as
// stored: the engine block, the lobster lying on its resin, the tooth crown up (+z), the aneurism
// and the hydrogen atom.
static const DatasetInfo kDatasets[] = {
    {"engine", {1, 1, 1}, {1, 0, 0}, {0, 0, 1}, 1, "engine", "engine-iso"},
    {"bonsai", {1, 1, 1}, {1, 0, 0}, {0, 1, 0}, 1, "bonsai", "bonsai-iso"},
    {"aneurism", {1, 1, 1}, {1, 0, 0}, {0, 0, 1}, 1, "aneurism", "aneurism-iso"},
    {"boston_teapot", {1, 1, 1}, {0, 0, 1}, {0, -1, 0}, 1, "teapot", "teapot-iso"},
    {"cthead", {1, 1, 2}, {0, -1, 0}, {0, 0, -1}, -1, "cthead-bone", "cthead-iso"},
    {"lobster", {1, 1, 1.4f}, {1, 0, 0}, {0, 0, 1}, 1, "lobster", "lobster-iso"},
    {"tooth", {1, 1, 1}, {1, 0, 0}, {0, 0, 1}, 1, "tooth", "tooth-iso"},
    {"hydrogen_atom", {1, 1, 1}, {1, 0, 0}, {0, 0, 1}, 1, "hydrogen", "hydrogen-iso"},
};

const DatasetInfo *find_dataset(const std::string &name) {
    for (const DatasetInfo &d : kDatasets)
        if (name == d.name) return &d;
    return nullptr;
}

const std::vector<Preset> &presets() {
    static const std::vector<Preset> list = {
        {"engine", "engine (uint8)", "engine block: translucent metal, dense parts orange",
         "0 0 0 0 0\n60 0 0 0 0\n90 0.45 0.55 0.85 0.01\n150 0.8 0.8 0.9 0.04\n200 1 0.6 0.2 0.4\n255 1 0.9 0.6 0.8\n"},
        {"engine-iso", "engine (uint8)", "engine block: opaque surface at 100",
         "0 0 0 0 0\n95 0 0 0 0\n105 0.85 0.85 0.9 1\n255 0.95 0.9 0.8 1\n"},
        {"bonsai", "bonsai (uint8)", "bonsai: translucent leaves, brown trunk, pot",
         "0 0 0 0 0\n35 0 0 0 0\n50 0.3 0.8 0.2 0.03\n90 0.35 0.7 0.2 0.06\n130 0.6 0.4 0.2 0.3\n255 0.95 0.85 0.7 0.7\n"},
        {"bonsai-iso", "bonsai (uint8)", "bonsai: opaque surface at 40",
         "0 0 0 0 0\n38 0 0 0 0\n45 0.4 0.75 0.3 1\n120 0.6 0.45 0.25 1\n255 0.9 0.85 0.75 1\n"},
        {"aneurism", "aneurism (uint8)", "aneurysm: translucent vessels",
         "0 0 0 0 0\n40 0 0 0 0\n80 0.8 0.2 0.1 0.05\n160 1 0.5 0.3 0.3\n255 1 0.9 0.8 0.9\n"},
        {"aneurism-iso", "aneurism (uint8)", "aneurysm: opaque vessel surface at 80",
         "0 0 0 0 0\n75 0 0 0 0\n85 0.9 0.35 0.25 1\n255 1 0.85 0.75 1\n"},
        {"teapot", "boston_teapot (uint8)", "Boston teapot: translucent pot, lobster inside",
         "0 0 0 0 0\n30 0 0 0 0\n50 0.5 0.6 0.85 0.01\n90 0.9 0.8 0.6 0.05\n128 1 1 1 0.5\n255 1 1 1 0.8\n"},
        {"teapot-iso", "boston_teapot (uint8)", "Boston teapot: opaque surface at 45",
         "0 0 0 0 0\n42 0 0 0 0\n50 0.75 0.8 0.9 1\n255 1 1 1 1\n"},
        {"cthead", "cthead (raw CT units)", "CT head (raw units): faint skin, translucent bone",
         "0 0 0 0 0\n600 0 0 0 0\n900 0.9 0.6 0.5 0.004\n1100 0.9 0.7 0.6 0.008\n1350 0.9 0.8 0.7 0\n1600 1 1 0.9 0.15\n3272 1 1 1 0.8\n"},
        {"cthead-iso", "cthead (raw CT units)", "CT head (raw units): opaque bone surface at 1500",
         "0 0 0 0 0\n1450 0 0 0 0\n1550 0.95 0.92 0.85 1\n3272 1 1 1 1\n"},
        {"lobster", "lobster (uint8)", "lobster in resin: translucent shell",
         "0 0 0 0 0\n40 0 0 0 0\n60 0.8 0.3 0.2 0.02\n130 1 0.6 0.4 0.2\n255 1 0.9 0.8 0.6\n"},
        {"lobster-iso", "lobster (uint8)", "lobster in resin: opaque shell surface at 50",
         "0 0 0 0 0\n45 0 0 0 0\n55 0.95 0.45 0.3 1\n255 1 0.85 0.75 1\n"},
        {"tooth", "tooth (uint8)", "tooth (background 74-79): translucent dentin, bright enamel",
         "0 0 0 0 0\n100 0 0 0 0\n140 0.9 0.8 0.6 0.02\n180 0.9 0.8 0.7 0.05\n220 1 1 1 0.3\n255 1 1 1 0.6\n"},
        {"tooth-iso", "tooth (uint8)", "tooth: opaque surface at 130",
         "0 0 0 0 0\n125 0 0 0 0\n135 0.95 0.9 0.8 1\n255 1 1 1 1\n"},
        {"hydrogen", "hydrogen_atom (uint8)", "hydrogen atom: translucent probability cloud",
         "0 0 0 0 0\n8 0 0 0 0\n20 0.2 0.4 1 0.02\n50 0.9 0.5 0.2 0.1\n255 1 1 1 0.5\n"},
        {"hydrogen-iso", "hydrogen_atom (uint8)", "hydrogen atom: opaque surface at 30",
         "0 0 0 0 0\n28 0 0 0 0\n34 0.3 0.5 1 1\n255 1 0.9 0.8 1\n"},
        {"ramp", "any uint8 scan", "generic uint8 ramp: transparent below 32, then grey to white",
         "0 0 0 0 0\n32 0 0 0 0\n255 1 1 1 0.3\n"},
        // Modality presets. CT ones are in Hounsfield units (int16 CT: air -1000, fat about -100,
        // water 0, soft tissue 20-80, contrast-filled vessels 150-400, bone 300 and up); cthead is
        // raw 12-bit scanner units, about HU + 1024, so it has its own copies below.
        {"ct-bone", "CT in HU (int16)", "CT in HU: bone (above ~250 HU), ivory, soft tissue hidden",
         "-1024 0 0 0 0\n200 0 0 0 0\n300 0.9 0.82 0.7 0.25\n700 1 0.95 0.88 0.8\n3071 1 1 1 0.95\n"},
        {"ct-skin", "CT in HU (int16)", "CT in HU: opaque skin surface at about -200 HU",
         "-1024 0 0 0 0\n-300 0 0 0 0\n-200 0.95 0.75 0.65 1\n3071 0.95 0.8 0.7 1\n"},
        {"ct-vessels", "CT angiography in HU", "CT angiography in HU: contrast vessels red (150-400 HU), bone faint",
         "-1024 0 0 0 0\n120 0 0 0 0\n180 0.75 0.1 0.08 0.3\n350 1 0.35 0.25 0.8\n450 1 0.9 0.85 0.05\n3071 1 1 1 0.1\n"},
        {"cthead-bone", "cthead (raw CT units)", "cthead (raw units, ~HU + 1024): bone, as ct-bone",
         "0 0 0 0 0\n1224 0 0 0 0\n1324 0.9 0.82 0.7 0.25\n1724 1 0.95 0.88 0.8\n4095 1 1 1 0.95\n"},
        {"cthead-skin", "cthead (raw CT units)", "cthead (raw units, ~HU + 1024): opaque skin, as ct-skin",
         "0 0 0 0 0\n724 0 0 0 0\n824 0.95 0.75 0.65 1\n4095 0.95 0.8 0.7 1\n"},
        // For --mode mip|minip: a projection shows the transfer function at one value per pixel,
        // as given (no step correction), so these are opaque grey scales over a window.
        {"mip", "uint8, MIP/MinIP", "uint8, for --mode mip|minip: black at 0 to white at 255, opaque",
         "0 0 0 0 1\n255 1 1 1 1\n"},
        {"ct-mip", "CT in HU, MIP/MinIP", "CT in HU, for --mode mip: black at 0 HU (soft tissue and below) to white at 1500",
         "-1024 0 0 0 1\n0 0 0 0 1\n1500 1 1 1 1\n3071 1 1 1 1\n"},
        {"mri", "MR (8-bit, T1-like)", "8-bit MRI (T1-like): background below 25 hidden, tissue warm and translucent",
         "0 0 0 0 0\n25 0 0 0 0\n60 0.55 0.35 0.3 0.01\n120 0.9 0.7 0.55 0.04\n200 1 0.95 0.85 0.12\n255 1 1 1 0.2\n"},
    };
    return list;
}

const Preset *find_preset(const std::string &name) {
    for (const Preset &p : presets())
        if (name == p.name) return &p;
    return nullptr;
}

}  // namespace hso_tools
