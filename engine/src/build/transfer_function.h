// The transfer function: the caller's RGBA table over a scalar window, the per-step baked copy
// the renderer classifies samples with, and the transparency table the octrees consult.
//
// Transparency: 8-bit bin q (see Quantizer) is "transparent" when no value in it, widened by the
// worst rounding a float trilinear sample can add, reaches a table entry with opacity > 0
// (including the entries linear interpolation blends in). bin_prefix[q] counts the
// non-transparent bins below q, so a node's range [lo, hi] is fully transparent exactly when
// bin_prefix[hi + 1] == bin_prefix[lo]: O(1), and no octree depends on the transfer function.
#pragma once

#include <cstdint>

#include "arena/engine.h"
#include "build/bin_ranges.h"
#include "classify/classify.h"
#include "octree/octree.h"

namespace hso {

hso_status validate_transfer_function(const hso_transfer_function_desc *tf);

// Copies a validated table into the engine and rebuilds the transparency tables. O(entries).
void store_transfer_function(Engine *e, const hso_transfer_function_desc *tf);

// Bakes colour and step-corrected opacity 1 - (1 - alpha)^step for a render step (cached), as
// the table rows classify.h describes.
void bake_for_step(Engine *e, float step);

Classifier make_classifier(const Engine &e);

}  // namespace hso
