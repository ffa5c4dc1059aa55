// Asteroid ring: circular Kepler orbits (angular speed sqrt(GM / r^3)) in planes tilted slightly
// off the x-z plane, so the ring has a thickness without any asteroid leaving its orbit.
// Angles are accumulated and reduced in double: at t = 1e6 s an angle of ~1e5 rad keeps ~1e-11 rad
// of precision, where float would already be off by ~1e-2 rad.
#include "demo_scenes/asteroid_ring.h"

#include <algorithm>
#include "core/contract.h"
#include <cmath>
#include <numbers>

#include "core/thread_pool.h"
#include "demo_scenes/split_mix.h"

namespace boxcast {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr float kAnimationPeriod = 60.0f;  // s: phases are spread over one period
// Orbits per worker, at least (ThreadPool::workersFor).
constexpr uint32_t kMinOrbitsPerWorker = 16384;

}  // namespace

double AsteroidRing::angularSpeed(double orbit_radius) {
  return std::sqrt(kGravitationalParameter / (orbit_radius * orbit_radius * orbit_radius));
}

AsteroidRing::AsteroidRing(const AsteroidRingSettings& settings) : settings_(settings) {
  BC_REQUIRE(settings.inner_radius > 0 && settings.inner_radius <= settings.outer_radius);
  SplitMix64 random{0xA57E401D5EEDull ^ (uint64_t(settings.seed) << 20)};
  const double middle = 0.5 * (settings.inner_radius + settings.outer_radius);
  const double half_width = 0.5 * (settings.outer_radius - settings.inner_radius);
  const uint32_t pack_count = std::max(settings.pack_count, 1u);
  orbits_.resize(settings.count);
  instances_.resize(settings.count);
  for (uint32_t i = 0; i < settings.count; ++i) {
    Orbit& orbit = orbits_[i];
    // Sum of two uniforms: a triangular density, densest in the middle of the ring.
    orbit.radius = middle + half_width * (random.uniform(0, 1) + random.uniform(0, 1) - 1);
    orbit.angular_speed = angularSpeed(orbit.radius);
    orbit.start_angle = random.uniform(0, kTwoPi);
    // Tilt at most asin(thickness / 2r): the highest point of the orbit is within the thickness.
    const double node_angle = random.uniform(0, kTwoPi);
    const double sin_tilt = random.uniform(-1, 1) * 0.5 * settings.thickness / orbit.radius;
    const double cos_tilt = std::sqrt(1 - sin_tilt * sin_tilt);
    // Counter-clockwise seen from +y: the angle runs from x towards -z.
    orbit.node = {std::cos(node_angle), 0, -std::sin(node_angle)};
    orbit.ahead = {-std::sin(node_angle) * cos_tilt, sin_tilt, -std::cos(node_angle) * cos_tilt};
    orbit.spin_axis = random.unitVector();
    orbit.spin_rate = random.uniform(0.2, 1.5) * (random.next() & 1 ? 1 : -1);
    orbit.start_rotation =
        glm::angleAxis(random.uniform(0, kTwoPi), random.unitVector());

    // Squared uniform: many small asteroids, few large ones.
    const double u = random.uniform(0, 1);
    const double base = settings.min_scale + (settings.max_scale - settings.min_scale) * u * u;
    const glm::dvec3 stretch(random.uniform(0.7, 1.3), random.uniform(0.7, 1.3),
                             random.uniform(0.7, 1.3));
    const uint32_t pack = uint32_t(random.next() % pack_count);
    instances_[i].scale_pack = glm::vec4(glm::vec3(base * stretch), float(pack));
    instances_[i].position_phase.w = float(random.uniform(0, kAnimationPeriod));
  }
  workers_ = ThreadPool::workersFor(settings.threads, settings.count, kMinOrbitsPerWorker);
  if (workers_ > 1) pool_ = std::make_shared<ThreadPool>();
  update(0.0);
}

void AsteroidRing::update(double time_s) {
  auto orbitSlice = [&](unsigned w) {
    const uint32_t n = uint32_t(orbits_.size());
    for (uint32_t i = sliceBegin(n, workers_, w), end = sliceBegin(n, workers_, w + 1); i < end; ++i) {
      const Orbit& orbit = orbits_[i];
      const double angle = std::fmod(orbit.start_angle + orbit.angular_speed * time_s, kTwoPi);
      const glm::dvec3 position =
          orbit.radius * (std::cos(angle) * orbit.node + std::sin(angle) * orbit.ahead);
      const double spin = std::fmod(orbit.spin_rate * time_s, kTwoPi);
      const glm::dquat rotation = glm::angleAxis(spin, orbit.spin_axis) * orbit.start_rotation;
      shader::InstanceData& instance = instances_[i];
      instance.position_phase = glm::vec4(glm::vec3(position), instance.position_phase.w);
      instance.rotation = glm::vec4(float(rotation.x), float(rotation.y), float(rotation.z),
                                    float(rotation.w));
    }
  };
  if (pool_)
    pool_->forEachWorker(workers_, orbitSlice);
  else
    orbitSlice(0);
}

}  // namespace boxcast
