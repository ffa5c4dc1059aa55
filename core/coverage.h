// Coverage masks compared away from their silhouettes: the holes an impostor leaves in its mesh and
// the phantoms it shows beside it. A pixel counts only where it and its 8 neighbours share its
// coverage in the mask that covers it: in the 1-pixel silhouette band a half-texel shift of an edge
// is no loss, inside it a missing pixel is a part lost (a leg, an ear, a horn). The GPU images
// (runtime/image_metrics.h) and the bake report (baker/bake_report.h) count them with this code.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace boxcast {

struct CoverageDiff {
  size_t holes = 0;     // covered by `truth` and its neighbours, not by `test`
  size_t phantoms = 0;  // covered by `test` and its neighbours, not by `truth`
};

// Masks are row-major width x height, non-zero = covered; the image's border counts as uncovered.
CoverageDiff coverageDiff(const std::vector<uint8_t>& truth, const std::vector<uint8_t>& test, int width,
                          int height);

// Pixels both masks cover away from either silhouette: each mask covers the pixel and its 8
// neighbours. Where the colour error is measured (the surface's colour, not its outline).
std::vector<uint8_t> sharedInterior(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b, int width,
                                    int height);

}  // namespace boxcast
