#include "baker/deform.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/input_error.h"

namespace boxcast {

Deformation deformationFromName(const std::string& name) {
  if (name == "swim") return Deformation::kSwim;
  if (name == "flap") return Deformation::kFlap;
  if (name == "wobble") return Deformation::kWobble;
  if (name == "dart") return Deformation::kDart;
  if (name == "rest") return Deformation::kRest;
  throw InputError("--deform", "expected swim, flap, wobble, dart or rest, got '" + name + "'");
}

const char* deformationName(Deformation deformation) {
  switch (deformation) {
    case Deformation::kSwim: return "swim";
    case Deformation::kFlap: return "flap";
    case Deformation::kWobble: return "wobble";
    case Deformation::kDart: return "dart";
    case Deformation::kRest: return "rest";
  }
  return "?";
}

TriangleMesh deformFrame(const TriangleMesh& rest, Deformation deformation, int frame, int frame_count) {
  const int n = std::max(frame_count, 1);
  const int f = ((frame % n) + n) % n;  // periodic: frame n is frame 0, exactly
  const float phase = 2.0f * 3.14159265358979f * static_cast<float>(f) / static_cast<float>(n);
  const Box bounds = rest.bounds();
  const glm::vec3 size = bounds.size(), centre = bounds.centre();
  // Axes by extent: long (body or span), mid, short.
  std::array<int, 3> axes = {0, 1, 2};
  std::sort(axes.begin(), axes.end(), [&](int a, int b) { return size[a] > size[b]; });
  const int along = axes[0], mid = axes[1], across = axes[2];
  const float length = size[along];

  TriangleMesh out = rest;
  for (glm::vec3& p : out.positions) {
    const float s = (p[along] - bounds.min[along]) / length;  // 0..1 along the body
    switch (deformation) {
      case Deformation::kSwim:
      case Deformation::kDart: {
        // Amplitude grows towards the tail (s = 1); the wave travels one body length per loop.
        const float amplitude = deformation == Deformation::kDart ? 0.2f : 0.1f;
        p[mid] += amplitude * length * s * s * std::sin(phase - 2.0f * 3.14159265f * s);
        break;
      }
      case Deformation::kRest:
        break;
      case Deformation::kFlap: {
        const float reach = std::abs(p[along] - centre[along]) / (0.5f * length);  // 0 at the body
        p[across] += 0.3f * length * reach * reach * std::sin(phase);
        break;
      }
      case Deformation::kWobble: {
        const float k = 0.12f * std::sin(phase);
        p[along] = centre[along] + (p[along] - centre[along]) * (1.0f + k);
        p[mid] = centre[mid] + (p[mid] - centre[mid]) / (1.0f + k);
        break;
      }
    }
  }
  computeCornerNormals(out);
  return out;
}

}  // namespace boxcast
