// The impostor shader's search methods, by value and by name (no Vulkan here: the scene parser
// and the command line name them too).
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace boxcast {

// How a ray finds its hit in the layers after the entry point (the specialization constant
// BC_SPEC_SEARCH; the values are kSearch* in shaders/shared/raycast.h, which implements them).
// linear_steps / refine_steps mean, per method:
//   linear_*:    linear_steps samples across the ray, refine_steps bisections or ITP steps;
//   adaptive_*:  linear_steps samples, more on rays longer than a box side: the same spacing in
//                texels as on a side-long ray (up to 2x the count; see adaptiveStepCount);
//   minmax_skip: empty-space skipping over a min/max pyramid, then the exact intersection with
//                the bilinear reconstruction; the walk (pyramid fetches plus cells solved) is
//                capped at 4 x linear_steps (the default 10 gives 40, enough for 99 % of rays),
//                after which the rest of the ray is marched with adaptive_secant (16 steps,
//                refine_steps). Planar packs only: on a cube map it runs adaptive_secant with 16
//                steps (cube_raycast.h);
//   texel_secant: samples spaced by a texel of the bake, or a quarter pixel of the screen where that
//                is coarser (raycast.h, kPixelCellFraction), at
//                linear_steps samples per 10 such cells (10: one per cell), then refine_steps ITP
//                steps; nothing that wide is stepped over, and small instances take few samples.
enum class SearchMethod : int {
  linear_binary = 0,    // Risser / Policarpo: fixed linear steps, then binary refinement
  linear_secant = 1,    // fixed linear steps, then ITP (safeguarded false position)
  adaptive_binary = 2,  // step count from the ray's length in texels, then binary refinement
  adaptive_secant = 3,  // step count from the ray's length in texels, then ITP
  minmax_skip = 4,      // min/max pyramid empty-space skipping, exact bilinear intersection
  texel_secant = 5,     // one sample per texel (or quarter pixel, if coarser) along the ray, then ITP
};
inline constexpr SearchMethod kSearchMethods[] = {SearchMethod::linear_binary, SearchMethod::linear_secant,
                                                  SearchMethod::adaptive_binary, SearchMethod::adaptive_secant,
                                                  SearchMethod::minmax_skip, SearchMethod::texel_secant};
inline const char* searchMethodName(SearchMethod m) {
  switch (m) {
    case SearchMethod::linear_binary: return "linear+binary";
    case SearchMethod::linear_secant: return "linear+secant";
    case SearchMethod::adaptive_binary: return "adaptive+binary";
    case SearchMethod::adaptive_secant: return "adaptive+secant";
    case SearchMethod::minmax_skip: return "minmax-skip";
    case SearchMethod::texel_secant: return "texel+secant";
  }
  return "?";
}

// The default search and budget, chosen on the real-mesh corpus (docs/results/measurements.md,
// "Accuracy against time, on real meshes"): the cheapest budget whose worst view, alone and in a crowd, keeps every part a
// texel and a pixel wide. Risser's 10 linear +
// 8 binary steps over the whole box lose legs, ears and horns on real models.
inline constexpr SearchMethod kDefaultSearch = SearchMethod::texel_secant;
inline constexpr int kDefaultLinearSteps = 10;  // texel+secant: one sample per resolved cell
inline constexpr int kDefaultRefineSteps = 2;  // ITP steps, then the bracket's root (raycast.h, bracketRoot)

// The method a name (searchMethodName's spelling) stands for, if any.
inline std::optional<SearchMethod> searchMethodFromName(std::string_view name) {
  for (SearchMethod m : kSearchMethods)
    if (name == searchMethodName(m)) return m;
  return std::nullopt;
}

// Every name, comma-separated, for error messages.
inline std::string searchMethodNames() {
  std::string names;
  for (SearchMethod m : kSearchMethods) names += (names.empty() ? "" : ", ") + std::string(searchMethodName(m));
  return names;
}

// The problem with a name that is none of them, as every parser of method names reports it.
inline std::string unknownSearchMethod(std::string_view name) {
  return "unknown search method '" + std::string(name) + "' (" + searchMethodNames() + ")";
}

}  // namespace boxcast
