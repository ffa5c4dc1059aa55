// How close an impostor image is to the mesh ground truth rendered with the same camera
// (`render --mode mesh`): silhouette IoU, view-depth error, colour PSNR. The GPU tests
// (tests/gpu/render_compare.h) and `boxcast bench accuracy` use the same code, so the numbers a
// bench prints are the numbers the tests hold to their bounds.
//
// Coverage is alpha > 0 (the renderer clears to alpha 0). Depth errors are |impostor - mesh| view
// depth (world units) over the pixels both cover. PSNR is over the pixels either covers, RGB,
// 8-bit peak (255): a pixel only one image covers is compared with the other's background, so
// silhouette errors count too; pixels neither covers would only dilute it and are left out.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "core/box.h"
#include "scene/camera.h"
#include "runtime/renderer.h"

namespace boxcast {

struct ImageComparison {
  size_t impostor_pixels = 0, mesh_pixels = 0, both_pixels = 0, either_pixels = 0;
  double iou = 1.0;                 // both / either (1 when neither covers anything)
  // Away from the 1-pixel silhouette band (core/coverage.h):
  size_t holes = 0;     // the mesh covers it and its neighbours, the impostor does not
  size_t phantoms = 0;  // the impostor covers it and its neighbours, the mesh does not
  double hole_fraction = 0.0;     // holes / mesh_pixels (0 if the mesh covers nothing)
  double phantom_fraction = 0.0;  // phantoms / mesh_pixels
  double median_depth_error = 0.0;  // world units, over pixels both cover (0 if none)
  double p99_depth_error = 0.0;
  double color_squared_error = 0.0;  // sum over the union's RGB channels, in (0..255)^2
  size_t color_samples = 0;          // channels summed: 3 per union pixel
  double psnr = 0.0;                 // dB; +inf when the colours agree exactly
  // The colour error where both images show the object: the mean over the pixels both cover away
  // from either silhouette (core/coverage.h, sharedInterior) of |impostor - mesh| averaged over R,
  // G and B, in 8-bit levels (0 when none). Silhouettes do not count here (IoU and holes measure
  // them), so it measures the surface's colour and shading: a wrong texture, a lost material, a
  // blurred texel.
  double mean_color_error = 0.0;
  std::vector<float> depth_errors;   // every both-covered pixel's error (keep_errors only)
};

// Compares two renders of the same size. `keep_errors` keeps the per-pixel depth errors, for
// percentiles pooled over many views (poolDepthErrors).
ImageComparison compareImages(const ColorImage& impostor, std::span<const float> impostor_depth,
                              const ColorImage& mesh, std::span<const float> mesh_depth,
                              bool keep_errors = false);

// The q-quantile (0..1) of `values`, by nth_element (reorders them); 0 for none.
double quantile(std::vector<float>& values, double q);

// PSNR in dB of a mean squared error on the 0..255 scale.
double psnrFromMse(double mse);

// The 6 exact axis directions (rays with zero components) and the 8 diagonals.
std::vector<glm::vec3> fourteenViewDirections();

// A camera looking at the box centre from `direction`, 1.4 diagonals away, 45 degrees: the whole
// box is in view from every direction.
Camera cameraFor(const Box& box, glm::vec3 direction);

}  // namespace boxcast
