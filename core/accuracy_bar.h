// The accuracy a pack is held to, and the representation `auto` draws because of it. The bake
// report measures each representation against its mesh (baker/bake_report.h); the bake grows what
// falls short, and the runtime's `auto` draws whichever measured better.
#pragma once

#include <string>
#include <vector>

#include "core/pack.h"

namespace boxcast {

// The bar (tests/gpu/test_real_meshes.cpp holds the real-mesh corpus to it): the worst view's IoU,
// its holes, and the median depth error over the box diagonal.
inline constexpr double kIouBar = 0.97, kHoleBar = 0.01, kDepthErrorBar = 0.005;
// The colour bar: the worst view's mean colour error, in 8-bit levels (tests/gpu/test_real_assets.cpp
// holds textured assets to it on the GPU; the report measures the albedo on the CPU).
inline constexpr double kColorErrorBar = 4.0;

// The report of `representation` ("planar" or "cube") in `report`, or nullptr.
const RepresentationReport* reportFor(const std::vector<RepresentationReport>& report,
                                      const std::string& representation);

// True for a report that meets the bar, and for one that was not checked (view_count 0). The shape
// bar: IoU, holes and depth, what growing the bake can mend.
bool meetsAccuracyBar(const RepresentationReport& report);
// The colour bar, on its own: a planar bake cannot colour the faces its rays run along however
// finely it is baked, so colour chooses between representations but does not grow them.
bool meetsColorBar(const RepresentationReport& report);

// The representation ("planar" or "cube") that `auto` draws from a pack holding both: the one that
// meets the shape bar where the other does not, then the one that meets the colour bar where the
// other does not, else the one with the higher worst-view IoU, holes breaking a tie. Planar where the two measure alike (within kRepresentationTie) or either report
// is missing, which is what `auto` drew before it read the reports. A pack with one representation
// draws that one.
inline constexpr double kRepresentationTie = 1e-3;
std::string automaticRepresentation(const std::vector<RepresentationReport>& report, bool has_planar, bool has_cube);

}  // namespace boxcast
