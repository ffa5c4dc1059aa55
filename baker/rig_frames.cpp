#include "baker/rig_frames.h"

#include <cmath>
#include <exception>
#include <mutex>

#include "baker/mesh_loader.h"
#include "core/input_error.h"
#include "core/thread_pool.h"

namespace boxcast {

TriangleMesh posedMesh(const Rig& rig, const LocalPose& pose, const std::filesystem::path& source) {
  TriangleMesh mesh = rig.bind_mesh;
  mesh.positions = posedPositions(rig, pose);
  mesh.corner_normals.clear();
  return finishMesh(source, std::move(mesh), false);
}

ClipEntry clipEntryFor(const Clip& clip, int first_frame, double fps) {
  ClipEntry entry;
  entry.name = clip.name;
  entry.first_frame = first_frame;
  entry.loop = true;
  if (!(clip.duration_s > 0.0)) {
    entry.frame_count = 1;
    entry.frames_per_second = fps;
    return entry;
  }
  entry.frame_count = std::max(1, int(std::lround(clip.duration_s * fps)));
  entry.frames_per_second = entry.frame_count / clip.duration_s;
  return entry;
}

namespace {

std::string clipList(const Rig& rig) {
  std::string list;
  for (const Clip& c : rig.clips) list += (list.empty() ? "" : ", ") + c.name;
  return list.empty() ? "none" : list;
}

}  // namespace

RigFrames poseClipFrames(const Rig& rig, const std::filesystem::path& source, const std::vector<std::string>& names,
                         double fps, int max_frames, unsigned threads) {
  std::vector<size_t> chosen;
  if (names.empty()) {
    for (size_t c = 0; c < rig.clips.size(); ++c) chosen.push_back(c);
  } else {
    for (const std::string& name : names) {
      const int c = rig.findClip(name);
      if (c < 0) throw InputError("--clips", "'" + name + "' is not a clip of " + source.string() + " (its clips: " + clipList(rig) + ")");
      chosen.push_back(size_t(c));
    }
  }
  if (chosen.empty()) throw InputError(source, "has no animation clips to bake");
  RigFrames out;
  out.animation.source = "rig";
  // (clip, time) of every frame, in table order.
  std::vector<std::pair<size_t, double>> times;
  for (size_t c : chosen) {
    const ClipEntry entry = clipEntryFor(rig.clips[c], int(times.size()), fps);
    for (int k = 0; k < entry.frame_count; ++k) times.emplace_back(c, k / entry.frames_per_second);
    out.animation.clips.push_back(entry);
    if (int(times.size()) > max_frames)
      throw InputError("--clips", source.string() + ": the clips take more than " + std::to_string(max_frames) +
                                      " frames at " + std::to_string(int(std::lround(fps))) +
                                      " a second; name fewer with --clips or lower --fps");
  }
  out.animation.frame_count = int(times.size());
  out.meshes.resize(times.size());
  // Frames pose independently: one per worker at a time, the first error kept.
  ThreadPool pool;
  const unsigned workers = ThreadPool::workersFor(threads, uint32_t(times.size()), 2);
  std::mutex failure_mutex;
  std::exception_ptr failure;
  auto body = [&](unsigned w) {
    for (uint32_t f = sliceBegin(uint32_t(times.size()), workers, w); f < sliceBegin(uint32_t(times.size()), workers, w + 1); ++f) {
      try {
        out.meshes[f] = posedMesh(rig, samplePose(rig, times[f].first, times[f].second), source);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
      }
    }
  };
  pool.forEachWorker(workers, body);
  if (failure) std::rethrow_exception(failure);
  return out;
}

}  // namespace boxcast
