// Helpers for the GPU tests: bake the analytic test shapes, render impostor and ground truth with
// the same camera, and compare them the way the issue states it (silhouette IoU, depth error).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "core/pack.h"
#include "core/triangle_mesh.h"
#include "runtime/renderer.h"

namespace boxcast::test {

struct ViewComparison {
  double iou = 0.0;                 // |impostor ∩ mesh| / |impostor ∪ mesh| of alpha coverage
  double median_depth_error = 0.0;  // median |Δ view depth| over pixels both cover (world units)
  size_t mesh_pixels = 0;
};

// The 6 exact axis directions (zero ray components) and the 8 diagonals.
std::vector<glm::vec3> fourteenViewDirections();

// Camera looking at the box centre from `direction`, far enough to see the whole box.
Camera cameraFor(const Box& box, glm::vec3 direction);

ViewComparison compareViews(const ColorImage& impostor, const std::vector<float>& impostor_depth,
                            const ColorImage& mesh, const std::vector<float>& mesh_depth);

// One unrotated, unscaled instance of pack 0 at the origin, as the renderer draws it.
VisibleSet oneInstanceAtOrigin();

// A fresh folder under the system temp dir, removed by the caller if it wants.
std::filesystem::path scratchFolder(const std::string& name);

}  // namespace boxcast::test
