// Boids (Reynolds 1987), stepped at a fixed time step on a uniform grid, in parallel.
//
// Each step: (1) counting-sort the boids into cells of the neighbour radius, in parallel (neighbour_grid.h);
// (2) permute the state into that cell order and copy a snapshot of positions, velocities and
// species (one pass, in parallel); (3) move the predator (one thread); (4) in parallel over slices
// of the sorted boids: gather the snapshot's 27 cells around each cell once into a padded
// structure of arrays (`around`), sum each boid's neighbours over it in vectorised lanes, and
// integrate the boid. Step 4 reads only the snapshot and writes only the boid's own slot, so
// slices never race and no slicing changes a bit.
//
// The rules are accelerations. Separation: the sum of -d / |d|^2 over boids closer than the
// separation radius (the inverse distance weighting of Reynolds' paper). Alignment: the mean
// velocity of the neighbours of the same species minus the boid's own. Cohesion: their mean
// offset. Those three, weighted, are clamped to max_acceleration together, and the avoidance terms
// (walls, obstacles, the predator) come on top unclamped: avoidance has priority over flocking
// (Reynolds' "prioritized acceleration allocation"), so a dense school cannot push a boid through
// a wall.
#include "demo_scenes/flock.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <stdexcept>
#include <string>

#include <glm/gtc/quaternion.hpp>

#include "core/thread_pool.h"
#include "demo_scenes/split_mix.h"

namespace boxcast {

// Flock::gait_ before a boid's first update.
constexpr uint8_t kGaitUnchosen = 2;
namespace {

// The neighbour sums run in kLanes independent partial sums, added up in lane order at the end:
// the compiler vectorises them, and the order is fixed, so the result is too.
constexpr uint32_t kLanes = 4;
// Below this many boids per worker, waking a helper costs more than it saves.
constexpr uint32_t kMinBoidsPerWorker = 1024;
// The lateral acceleration (units/s^2) that banks a boid by 0.7 kMaxBank; the bank stays under
// kMaxBank and follows its target with a time constant of 1 / kBankRate seconds.
constexpr float kBankReference = 10.0f;
constexpr float kMaxBank = 1.0f;  // radians
constexpr float kBankRate = 4.0f;

// A direction fixed by a boid's index, for the cases that have none of their own (coincident
// boids, a boid at an obstacle's centre, zero velocity): deterministic and different per boid.
glm::vec3 fallbackDirection(uint32_t id) {
  SplitMix64 random{0xF10C4ull + uint64_t(id) * 0x9E3779B97F4A7C15ull};
  return glm::vec3(random.unitVector());
}

float square(float x) { return x * x; }

}  // namespace

// The boids as the neighbour sums read them, structure of arrays: the whole flock in cell order
// (the snapshot, Flock::sorted_) or the candidates around one cell (`around` in stepRange), padded
// to whole blocks of kLanes with boids too far away to count (see sumCandidates).
struct Flock::Sorted {
  static constexpr float kFar = 1e18f;  // squared, still finite in float
  // Runs are copied in whole blocks of kCopyBlock floats (one or two vector moves per array, where
  // a run holds a few boids), past their end: the next run or the padding overwrites the excess.
  // So every array keeps kCopyBlock readable (and writable) floats beyond its padded size.
  static constexpr uint32_t kCopyBlock = 16;
  std::vector<float> x, y, z, vx, vy, vz;
  std::vector<float> species;  // as float, so the lanes compare it like the rest
  uint32_t size = 0;           // without the padding
  void reserve(size_t count) {  // room for `count` boids, their padding and one block's excess
    const size_t need = (count + kLanes - 1) / kLanes * kLanes + kCopyBlock;
    if (x.size() < need)
      for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &species}) v->resize(std::max(need, 2 * x.size()));
  }
  void pad() {  // the padding of the last block: what sumCandidates reads (the excess is never summed)
    for (size_t i = size, end = paddedSize(); i < end; ++i)
      x[i] = y[i] = z[i] = kFar, vx[i] = vy[i] = vz[i] = 0.0f, species[i] = -1.0f;
  }
  void clear() { size = 0; }
  void append(const Sorted& from, uint32_t begin, uint32_t end) {
    const uint32_t count = end - begin, at = size;
    size += count;
    reserve(size);
    const auto copy = [&](std::vector<float>& to, const std::vector<float>& source) {
      float* __restrict d = to.data() + at;
      const float* __restrict f = source.data() + begin;
      // The first block unconditionally: a run rarely fills it, and a loop whose trip count
      // changes from run to run (0, 1 or 2 blocks) costs a mispredicted branch per run.
      std::memcpy(d, f, kCopyBlock * sizeof(float));
      for (size_t i = kCopyBlock; i < count; i += kCopyBlock) std::memcpy(d + i, f + i, kCopyBlock * sizeof(float));
    };
    copy(x, from.x), copy(y, from.y), copy(z, from.z);
    copy(vx, from.vx), copy(vy, from.vy), copy(vz, from.vz), copy(species, from.species);
  }
  uint32_t paddedSize() const { return uint32_t((size_t(size) + kLanes - 1) / kLanes * kLanes); }
};

namespace {

struct NeighbourSums {
  float count = 0, coincident = 0;  // same-species neighbours; boids at distance exactly 0
  float ox = 0, oy = 0, oz = 0;     // their offsets (cohesion)
  float ax = 0, ay = 0, az = 0;     // their velocities (alignment)
  float sx = 0, sy = 0, sz = 0;     // separation: sum of -d / |d|^2 over every species
};

// The candidates [0, count) (count a multiple of kLanes) against the boid at p. The sums are
// locals and the arrays restrict-qualified, so they stay in registers and the lanes vectorise.
// Padding boids lie kFar away: they add zeros, never a NaN.
void sumCandidates(const float* __restrict xs, const float* __restrict ys, const float* __restrict zs,
                   const float* __restrict vxs, const float* __restrict vys, const float* __restrict vzs,
                   const float* __restrict sps, uint32_t count, glm::vec3 p, float species, float r2,
                   float sep2, NeighbourSums& out) {
  float n[kLanes] = {}, zero[kLanes] = {}, ox[kLanes] = {}, oy[kLanes] = {}, oz[kLanes] = {};
  float ax[kLanes] = {}, ay[kLanes] = {}, az[kLanes] = {}, sx[kLanes] = {}, sy[kLanes] = {}, sz[kLanes] = {};
  for (uint32_t j = 0; j < count; j += kLanes) {
    for (uint32_t l = 0; l < kLanes; ++l) {
      const uint32_t i = j + l;
      const float dx = xs[i] - p.x, dy = ys[i] - p.y, dz = zs[i] - p.z;
      const float d2 = dx * dx + dy * dy + dz * dz;
      // Conditions as 0/1 products, not branches, so the lanes vectorise.
      const float near = float(int(d2 < r2) & int(sps[i] == species));
      n[l] += near;
      ox[l] += near * dx, oy[l] += near * dy, oz[l] += near * dz;
      ax[l] += near * vxs[i], ay[l] += near * vys[i], az[l] += near * vzs[i];
      const float push = float(int(d2 < sep2) & int(d2 > 0.0f)) / std::max(d2, 1e-30f);
      sx[l] -= push * dx, sy[l] -= push * dy, sz[l] -= push * dz;
      zero[l] += float(d2 == 0.0f);
    }
  }
  for (uint32_t l = 0; l < kLanes; ++l) {
    out.count += n[l], out.coincident += zero[l];
    out.ox += ox[l], out.oy += oy[l], out.oz += oz[l];
    out.ax += ax[l], out.ay += ay[l], out.az += az[l];
    out.sx += sx[l], out.sy += sy[l], out.sz += sz[l];
  }
}

}  // namespace

void checkFlockSettings(const FlockSettings& s) {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("flock: ") + what);
  };
  require(s.count >= 1 && s.count <= 4000000, "count must be 1..4000000");
  require(s.pack_count >= 1 && s.pack_count <= 255, "pack_count must be 1..255");
  require(s.neighbour_radius > 0 && std::isfinite(s.neighbour_radius), "neighbour_radius must be positive");
  require(s.separation_radius > 0 && s.separation_radius <= s.neighbour_radius,
          "separation_radius must be positive and at most neighbour_radius");
  for (float w : {s.separation_weight, s.alignment_weight, s.cohesion_weight, s.wall_weight, s.obstacle_weight,
                  s.predator_weight})
    require(w >= 0 && std::isfinite(w), "weights must be finite and >= 0");
  require(s.wall_margin > 0 && s.obstacle_margin > 0 && s.predator_radius > 0, "margins and radii must be positive");
  require(s.min_speed >= 0 && s.max_speed > 0 && s.min_speed <= s.max_speed && std::isfinite(s.max_speed),
          "speeds must satisfy 0 <= min_speed <= max_speed");
  require(s.predator_speed > 0 && std::isfinite(s.predator_speed), "predator_speed must be positive");
  require(s.max_acceleration > 0 && std::isfinite(s.max_acceleration), "max_acceleration must be positive");
  require(s.time_step > 0 && s.time_step <= 1, "time_step must be in (0, 1] s");
  const glm::vec3 extent = s.domain_max - s.domain_min;
  require(extent.x > 0 && extent.y > 0 && extent.z > 0, "domain_max must exceed domain_min on every axis");
  for (const SphereObstacle& o : s.obstacles) require(o.radius > 0 && std::isfinite(o.radius), "obstacle radii must be positive");
  require(s.min_scale > 0 && s.min_scale <= s.max_scale, "scales must satisfy 0 < min_scale <= max_scale");
  require(s.pack_scale.empty() || s.pack_scale.size() == s.pack_count, "pack_scale needs one entry per pack");
  require(s.animation_period_s >= 0, "animation_period_s must be >= 0");
  require(s.gait_clips.empty() || s.gait_clips.size() == s.pack_count, "gait_clips: one pair per species, or none");
  require(s.slow_gait > 0 && s.slow_gait <= s.fast_gait && s.gait_fade_s > 0,
          "gaits: 0 < slow_gait <= fast_gait, and gait_fade_s > 0");
  require(s.settle_s >= 0 && s.settle_s <= 3600, "settle_s must be in [0, 3600] s");
}

glm::vec3 flockDomainHalfSize(uint32_t count, float neighbour_radius, float per_neighbourhood, float aspect_y) {
  // volume = count / per_neighbourhood * r^3 = (2h)^2 * (2h * aspect_y)
  const double volume = double(count) / double(per_neighbourhood) * std::pow(double(neighbour_radius), 3.0);
  const float h = float(0.5 * std::cbrt(volume / double(aspect_y)));
  return {h, h * aspect_y, h};
}

Flock::Flock(const FlockSettings& settings) : settings_(settings), sorted_(std::make_unique<Sorted>()) {
  checkFlockSettings(settings_);
  const FlockSettings& s = settings_;
  grid_.configure(s.domain_min, s.domain_max, s.neighbour_radius);
  SplitMix64 random{0xB01D5ull ^ (uint64_t(s.seed) << 24)};
  const uint32_t n = s.count;
  position_.resize(n);
  velocity_.resize(n);
  species_.resize(n);
  scale_.resize(n);
  bank_.assign(n, 0.0f);
  clock_.resize(n);
  ids_.resize(n);
  // Start inside the walls' margin where the domain is wide enough, and outside the obstacles.
  glm::vec3 lo = s.domain_min, hi = s.domain_max;
  for (int a = 0; a < 3; ++a)
    if (hi[a] - lo[a] > 4.0f * s.wall_margin) lo[a] += s.wall_margin, hi[a] -= s.wall_margin;
  const double clock_span = s.animation_period_s > 0 ? s.animation_period_s : 10.0;
  for (uint32_t i = 0; i < n; ++i) {
    glm::vec3 p;
    for (int attempt = 0; attempt < 32; ++attempt) {
      p = {float(random.uniform(lo.x, hi.x)), float(random.uniform(lo.y, hi.y)), float(random.uniform(lo.z, hi.z))};
      bool clear = true;
      for (const SphereObstacle& o : s.obstacles) clear &= glm::length(p - o.centre) > o.radius + s.obstacle_margin;
      if (clear) break;
    }
    position_[i] = p;
    velocity_[i] = glm::vec3(random.unitVector() * random.uniform(s.min_speed, s.max_speed));
    species_[i] = uint8_t(random.next() % s.pack_count);
    const float species_scale = s.pack_scale.empty() ? 1.0f : s.pack_scale[species_[i]];
    scale_[i] = float(random.uniform(s.min_scale, s.max_scale)) * species_scale;
    clock_[i] = random.uniform(0.0, clock_span);
    ids_[i] = i;
  }
  random_state_ = random.state;
  if (!s.gait_clips.empty()) {
    gait_.assign(n, kGaitUnchosen);
    gait_since_.assign(n, -1e9);
  }
  predator_position_ = s.domain_min + 0.1f * (s.domain_max - s.domain_min);
  predator_velocity_ = glm::normalize(s.domain_max - s.domain_min) * s.predator_speed;
  predator_active_ = s.predator;
  const unsigned threads = ThreadPool::resolveThreads(s.threads);
  worker_contacts_.assign(threads, 0);
  if (threads > 1) pool_ = std::make_shared<ThreadPool>();
  const uint64_t settle_steps = uint64_t(std::floor(s.settle_s / s.time_step + 1e-9));
  for (uint64_t i = 0; i < settle_steps; ++i) step();
  steps_ = 0, time_s_ = 0.0;  // the settling happened before time 0
  updateInstances();
}

Flock::Flock(Flock&&) noexcept = default;
Flock& Flock::operator=(Flock&&) noexcept = default;
Flock::~Flock() = default;

void Flock::setPredator(bool active) { predator_active_ = active; }

uint32_t Flock::slotOf(uint32_t id) const {
  return uint32_t(std::find(ids_.begin(), ids_.end(), id) - ids_.begin());
}

bool Flock::trigger(std::string_view action) {
  if (action != "predator") return false;
  setPredator(!predator_active_);
  return true;
}

void Flock::advanceTo(double time_s) {
  const double dt = settings_.time_step;
  // The steps that fit in time_s, counted (not summed), so no rounding drift decides a step.
  const uint64_t target = time_s > 0 ? uint64_t(std::floor(time_s / dt + 1e-9)) : 0;
  while (steps_ < target) step();
  shown_time_s_ = std::max(time_s, 0.0);
  updateInstances();
}

void Flock::step() {
  const FlockSettings& s = settings_;
  const uint32_t n = size();
  const unsigned workers = ThreadPool::workersFor(s.threads, n, kMinBoidsPerWorker);
  grid_.build(position_, pool_.get(), workers);
  // The state itself is kept in cell order: each step moves boids little, so this gather reads
  // nearly in sequence, and the integration below writes in sequence, where writes by boid index
  // scattered over the whole flock (at 100k boids that cost more than the neighbour sums).
  Sorted& sorted = *sorted_;
  sorted.clear();
  sorted.reserve(n);
  sorted.size = n;
  const std::span<const uint32_t> order = grid_.sorted();
  const std::span<const uint32_t> cells = grid_.cells();
  // Positions and velocities in the new order go to the snapshot only: the integration reads them
  // there and writes every slot of position_ and velocity_ anew.
  next_species_.resize(n), next_scale_.resize(n);
  next_bank_.resize(n), next_clock_.resize(n), next_ids_.resize(n), slot_cell_.resize(n);
  auto gather = [&](unsigned w) {
    for (uint32_t k = sliceBegin(n, workers, w), end = sliceBegin(n, workers, w + 1); k < end; ++k) {
      const uint32_t from = order[k];
      const glm::vec3 p = position_[from], v = velocity_[from];
      next_species_[k] = species_[from], next_scale_[k] = scale_[from], next_bank_[k] = bank_[from];
      next_clock_[k] = clock_[from], next_ids_[k] = ids_[from], slot_cell_[k] = cells[from];
      sorted.x[k] = p.x, sorted.y[k] = p.y, sorted.z[k] = p.z, sorted.species[k] = float(species_[from]);
      sorted.vx[k] = v.x, sorted.vy[k] = v.y, sorted.vz[k] = v.z;
    }
  };
  if (workers > 1) pool_->forEachWorker(workers, gather); else gather(0);
  species_.swap(next_species_);
  scale_.swap(next_scale_), bank_.swap(next_bank_), clock_.swap(next_clock_), ids_.swap(next_ids_);
  sorted.pad();  // brute force reads the whole snapshot as the candidates of every boid

  if (predator_active_) {
    // The predator chases one boid, a new one every few seconds, as fast as it can turn.
    const uint64_t retarget_steps = std::max<uint64_t>(1, uint64_t(4.0 / s.time_step));
    if (steps_ % retarget_steps == 0) {
      SplitMix64 random{random_state_};
      predator_target_ = uint32_t(random.next() % n);
      random_state_ = random.state;
    }
    // position_ is not yet in this step's order: the snapshot is.
    const glm::vec3 to_target =
        glm::vec3(sorted.x[predator_target_], sorted.y[predator_target_], sorted.z[predator_target_]) -
        predator_position_;
    const float distance = glm::length(to_target);
    const glm::vec3 desired = distance > 1e-6f ? to_target / distance * s.predator_speed : predator_velocity_;
    glm::vec3 steer = desired - predator_velocity_;
    const float steer_length = glm::length(steer), turn = 1.5f * s.max_acceleration;
    if (steer_length > turn) steer *= turn / steer_length;
    predator_velocity_ += steer * float(s.time_step);
    const float speed = glm::length(predator_velocity_);
    if (speed > s.predator_speed) predator_velocity_ *= s.predator_speed / speed;
    predator_position_ = glm::clamp(predator_position_ + predator_velocity_ * float(s.time_step), s.domain_min,
                                    s.domain_max);
  }

  std::fill(worker_contacts_.begin(), worker_contacts_.end(), 0);
  auto integrate = [&](unsigned w) { stepRange(w, sliceBegin(n, workers, w), sliceBegin(n, workers, w + 1)); };
  if (workers > 1) pool_->forEachWorker(workers, integrate); else integrate(0);
  for (uint64_t c : worker_contacts_) contacts_ += c;
  ++steps_;
  time_s_ = double(steps_) * s.time_step;
}

void Flock::stepRange(unsigned worker, uint32_t begin, uint32_t end) {
  const FlockSettings& s = settings_;
  const Sorted& S = *sorted_;
  // The candidates around the current cell, gathered once for all the boids in it (in the
  // grid's fixed order of runs): one long loop instead of nine short ones per boid.
  thread_local Sorted around;
  uint32_t around_cell = UINT32_MAX;
  const float r2 = square(s.neighbour_radius), sep2 = square(s.separation_radius);
  const float dt = float(s.time_step);
  const float per_cruise = 1.0f / (0.5f * (s.min_speed + s.max_speed));
  const float per_wall_margin = 1.0f / s.wall_margin;
  uint64_t contacts = 0;
  for (uint32_t k = begin; k < end; ++k) {
    const glm::vec3 p(S.x[k], S.y[k], S.z[k]), v(S.vx[k], S.vy[k], S.vz[k]);
    const float species = S.species[k];
    const uint32_t id = ids_[k];  // the boid's own index, for its fallback direction
    // Sums over the candidates; the boid itself is among them (d = 0) and is taken out below.
    const Sorted* candidates = &S;  // brute force: every boid
    if (s.search == NeighbourSearch::kGrid) {
      const uint32_t cell = slot_cell_[k];
      if (cell != around_cell) {
        around_cell = cell;
        around.clear();
        grid_.forEachRun(grid_.cellCoords(p), [&](uint32_t run_begin, uint32_t run_end) {
          around.append(S, run_begin, run_end);
        });
        around.pad();
      }
      candidates = &around;
    }
    const Sorted& c = *candidates;
    NeighbourSums sums;
    sumCandidates(c.x.data(), c.y.data(), c.z.data(), c.vx.data(), c.vy.data(), c.vz.data(), c.species.data(),
                  c.paddedSize(), p, species, r2, sep2, sums);
    const float count = sums.count, coincident = sums.coincident;
    const float ox = sums.ox, oy = sums.oy, oz = sums.oz, ax = sums.ax, ay = sums.ay, az = sums.az;
    const float sx = sums.sx, sy = sums.sy, sz = sums.sz;
    glm::vec3 separation(sx, sy, sz);
    // Boids at exactly this point (besides itself) have no direction to be pushed from: each
    // takes its own fixed direction, so they part instead of dividing by zero.
    if (coincident > 1.0f) separation += fallbackDirection(id) * ((coincident - 1.0f) / (0.01f * sep2));
    glm::vec3 rules = s.separation_weight * separation;
    const float others = count - 1.0f;
    // Squared lengths compared, and one reciprocal multiplied: a square root or a division is
    // the slowest thing a boid does, and most boids need few of them.
    if (others > 0.0f) {
      const float per_other = 1.0f / others;
      const glm::vec3 mean_velocity = (glm::vec3(ax, ay, az) - v) * per_other;
      rules += s.alignment_weight * (mean_velocity - v) + s.cohesion_weight * (glm::vec3(ox, oy, oz) * per_other);
    }
    const float rules_length2 = glm::dot(rules, rules);
    if (rules_length2 > square(s.max_acceleration)) rules *= s.max_acceleration / std::sqrt(rules_length2);

    // Avoidance: soft walls, obstacles, the predator; each grows quadratically across its margin.
    glm::vec3 avoid(0.0f);
    // Without branches: a boid near a wall or not is a coin toss per boid, which mispredicts.
    for (int a = 0; a < 3; ++a) {
      const float below = p[a] - s.domain_min[a], above = s.domain_max[a] - p[a];
      const float push_in = std::max(1.0f - std::max(below, 0.0f) * per_wall_margin, 0.0f);
      const float push_out = std::max(1.0f - std::max(above, 0.0f) * per_wall_margin, 0.0f);
      avoid[a] += s.wall_weight * (square(push_in) - square(push_out));
    }
    for (const SphereObstacle& o : s.obstacles) {
      const glm::vec3 off = p - o.centre;
      const float distance = glm::length(off), gap = distance - o.radius;
      if (gap >= s.obstacle_margin) continue;
      const glm::vec3 out = distance > 1e-6f ? off / distance : fallbackDirection(id);
      avoid += s.obstacle_weight * square(1.0f - std::max(gap, 0.0f) / s.obstacle_margin) * out;
    }
    if (predator_active_) {
      const glm::vec3 off = p - predator_position_;
      const float distance = glm::length(off);
      if (distance < s.predator_radius) {
        const glm::vec3 away = distance > 1e-6f ? off / distance : fallbackDirection(id);
        avoid += s.predator_weight * (1.0f - distance / s.predator_radius) * away;
      }
    }
    // Head-on to what it avoids, a boid held above its minimum speed would brake forever and
    // never turn: avoidance that opposes the heading gets a sideways part, the boid's own side.
    if (glm::dot(avoid, avoid) > 0.0f) {
      const float avoid_length = glm::length(avoid), v_length = glm::length(v);
      if (v_length > 1e-6f && glm::dot(avoid, v) < -0.9f * avoid_length * v_length) {
        const glm::vec3 side = glm::cross(v / v_length, fallbackDirection(id));
        const float side_length = glm::length(side);
        if (side_length > 1e-3f) avoid += side * (0.7f * avoid_length / side_length);
      }
    }
    const glm::vec3 acceleration = rules + avoid;

    // Speed limits; a boid at rest keeps its heading if it has one, else takes its own.
    glm::vec3 velocity = v + acceleration * dt;
    float speed = glm::length(velocity);
    if (speed > s.max_speed) {
      velocity *= s.max_speed / speed;
      speed = s.max_speed;
    } else if (speed < s.min_speed) {
      const glm::vec3 heading = speed > 1e-6f ? velocity / speed : fallbackDirection(id);
      velocity = heading * s.min_speed;
      speed = s.min_speed;
    }
    glm::vec3 position = p + velocity * dt;
    // The hard boundary: the soft walls should have turned the boid; if not, it stops at the wall.
    for (int a = 0; a < 3; ++a) {
      if (position[a] < s.domain_min[a]) {
        position[a] = s.domain_min[a], velocity[a] = std::abs(velocity[a]), ++contacts;
      } else if (position[a] > s.domain_max[a]) {
        position[a] = s.domain_max[a], velocity[a] = -std::abs(velocity[a]), ++contacts;
      }
    }
    for (const SphereObstacle& o : s.obstacles) {
      const glm::vec3 off = position - o.centre;
      if (glm::dot(off, off) >= square(o.radius)) continue;
      const float distance = glm::length(off);
      const glm::vec3 out = distance > 1e-6f ? off / distance : fallbackDirection(id);
      position = o.centre + out * o.radius;
      velocity -= std::min(glm::dot(velocity, out), 0.0f) * out;
      ++contacts;
    }
    position_[k] = position;
    velocity_[k] = velocity;

    // Bank into the turn: roll by the lateral acceleration, smoothed. The side is forward x up,
    // (-v.z, 0, v.x) / |v|, so the acceleration along it is (a.z v.x - a.x v.z) over the
    // horizontal speed; straight up or down (a horizontal speed under 1e-4 of the speed) none.
    const float horizontal2 = velocity.x * velocity.x + velocity.z * velocity.z;
    const float lateral = horizontal2 > 1e-8f * glm::dot(velocity, velocity)
                              ? (acceleration.z * velocity.x - acceleration.x * velocity.z) / std::sqrt(horizontal2)
                              : 0.0f;
    // x / sqrt(1 + x^2): smooth, odd and saturating like atan, without a call into libm per boid.
    const float x = lateral * (1.0f / kBankReference);
    const float target_bank = kMaxBank * x / std::sqrt(1.0f + x * x);
    bank_[k] += (target_bank - bank_[k]) * std::min(1.0f, kBankRate * dt);
    if (s.animate) clock_[k] += double(dt) * double(speed * per_cruise);
  }
  worker_contacts_[worker] += contacts;
}

InstancePlayback Flock::gaitPlayback(uint32_t slot, double phase, float speed_over_cruise, double shown_s) {
  const FlockSettings& s = settings_;
  const std::array<uint32_t, 2>& clips = s.gait_clips[std::min<size_t>(species_[slot], s.gait_clips.size() - 1)];
  const uint32_t id = ids_[slot];
  uint8_t& gait = gait_[id];
  // Hysteresis: a boid near one threshold does not flicker between its gaits. Its first gait is
  // taken without a fade.
  const uint8_t wanted = speed_over_cruise > s.fast_gait ? 1 : speed_over_cruise < s.slow_gait ? 0 : gait;
  if (gait == kGaitUnchosen) {
    gait = wanted == kGaitUnchosen ? 0 : wanted;
  } else if (wanted != gait) {
    gait = wanted;
    gait_since_[id] = shown_s;
  }
  InstancePlayback playback;
  playback.play = {clips[gait], phase, 1.0};
  if (shown_s - gait_since_[id] < s.gait_fade_s) {
    playback.play.clip = clips[1 - gait];
    playback.fade = ClipFade{{clips[gait], phase, 1.0}, gait_since_[id], s.gait_fade_s};
  }
  return playback;
}

void Flock::updateInstances() {
  const FlockSettings& s = settings_;
  const uint32_t n = size();
  instances_.resize(n + (predator_active_ ? 1 : 0));
  const double period = s.animation_period_s;
  auto orient = [](glm::vec3 velocity, float bank, uint32_t id) {
    const float speed = glm::length(velocity);
    const glm::vec3 forward = speed > 1e-6f ? velocity / speed : glm::vec3(1, 0, 0);
    glm::vec3 side = glm::cross(forward, glm::vec3(0, 1, 0));
    const float side_length = glm::length(side);
    // Straight up or down: any side will do; the boid's own keeps neighbours from matching.
    side = side_length > 1e-4f ? side / side_length
                               : glm::normalize(glm::cross(forward, fallbackDirection(id)) + glm::vec3(0, 0, 1e-3f));
    const glm::vec3 level_up = glm::cross(side, forward);
    const glm::vec3 up = std::cos(bank) * level_up + std::sin(bank) * side;
    // Model +x along the heading, +y up, +z = x cross y.
    const glm::quat q = glm::quat_cast(glm::mat3(forward, up, glm::cross(forward, up)));
    return glm::vec4(q.x, q.y, q.z, q.w);
  };
  const unsigned workers = pool_ ? std::min<unsigned>(unsigned(worker_contacts_.size()),
                                                      std::max(1u, n / kMinBoidsPerWorker))
                                 : 1u;
  const bool gaits = !s.gait_clips.empty();
  if (gaits) playbacks_.resize(instances_.size());
  const double shown = s.animate ? shown_time_s_ : 0.0;
  const float per_cruise = 1.0f / (0.5f * (s.min_speed + s.max_speed));
  auto fill = [&](unsigned w) {
    for (uint32_t i = sliceBegin(n, workers, w), end = sliceBegin(n, workers, w + 1); i < end; ++i) {
      // A clip shows (time + phase): phase = clock - time plays the clock.
      double phase = clock_[i] - shown;
      if (period > 0) phase -= std::floor(phase / period) * period;
      shader::InstanceData& out = instances_[i];
      out.position_phase = glm::vec4(position_[i], float(phase));
      out.rotation = orient(velocity_[i], bank_[i], ids_[i]);
      out.scale_pack = glm::vec4(glm::vec3(scale_[i]), float(species_[i]));
      if (gaits) playbacks_[i] = gaitPlayback(i, phase, glm::length(velocity_[i]) * per_cruise, shown);
    }
  };
  if (workers > 1) pool_->forEachWorker(workers, fill); else fill(0);
  if (predator_active_) {
    // Drawn as a boid of the first species, three times the largest.
    const float scale = 3.0f * s.max_scale * (s.pack_scale.empty() ? 1.0f : s.pack_scale[0]);
    instances_[n] = {glm::vec4(predator_position_, 0.0f), orient(predator_velocity_, 0.0f, n),
                     glm::vec4(glm::vec3(scale), 0.0f)};
    if (gaits) playbacks_[n] = InstancePlayback{{s.gait_clips[0][0], 0.0, 1.0}, std::nullopt};
  }
}

}  // namespace boxcast
