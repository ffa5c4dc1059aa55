// Helpers for the GPU tests: bake the analytic test shapes, render impostor and ground truth with
// the same camera, and compare them the way the issue states it (silhouette IoU, depth error).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "core/pack.h"
#include "core/triangle_mesh.h"
#include "runtime/image_metrics.h"
#include "runtime/renderer.h"

namespace boxcast::test {

// The metrics themselves live in runtime/image_metrics.h (`boxcast bench accuracy` uses them too).
struct ViewComparison {
  double iou = 0.0;                 // |impostor ∩ mesh| / |impostor ∪ mesh| of alpha coverage
  double median_depth_error = 0.0;  // median |Δ view depth| over pixels both cover (world units)
  double p99_depth_error = 0.0;     // 99th percentile of the same
  double psnr = 0.0;                // colour PSNR (dB) over the pixels either covers
  size_t mesh_pixels = 0;
};

// The 6 exact axis directions (zero ray components) and the 8 diagonals; the camera that looks at
// the box centre from a direction (runtime/image_metrics.h).
using boxcast::cameraFor;
using boxcast::fourteenViewDirections;

ViewComparison compareViews(const ColorImage& impostor, const std::vector<float>& impostor_depth,
                            const ColorImage& mesh, const std::vector<float>& mesh_depth);

// One unrotated, unscaled instance of pack 0 at the origin, as the renderer draws it.
VisibleSet oneInstanceAtOrigin();

// A fresh folder under the system temp dir, removed by the caller if it wants.
std::filesystem::path scratchFolder(const std::string& name);

}  // namespace boxcast::test
