// Colormaps for projections and ramps (hso-render --colormap): grey, matplotlib's bone and hot
// (piecewise linear, exactly as matplotlib defines them) and its perceptual viridis, inferno,
// magma and plasma (256-entry tables).
#pragma once

#include <array>
#include <string>
#include <vector>

namespace hso_tools {

// The names --colormap takes, in the order --help lists them.
const std::vector<std::string> &colormap_names();
bool is_colormap(const std::string &name);

// The colormap as samples (t, r, g, b), t rising from 0 to 1, linear between them; empty for a
// name that is not a colormap.
std::vector<std::array<double, 4>> colormap_samples(const std::string &name);

}  // namespace hso_tools
