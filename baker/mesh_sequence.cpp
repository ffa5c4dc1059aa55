#include "baker/mesh_sequence.h"

#include "core/input_error.h"

namespace boxcast {

std::string formatFramePath(const std::string& pattern, int frame) {
  std::string out;
  int conversions = 0;
  for (size_t k = 0; k < pattern.size(); ++k) {
    if (pattern[k] != '%') {
      out += pattern[k];
      continue;
    }
    if (k + 1 < pattern.size() && pattern[k + 1] == '%') {
      out += '%';
      ++k;
      continue;
    }
    size_t at = k + 1;
    int width = 0;
    bool zero = false;
    if (at < pattern.size() && pattern[at] == '0') zero = true, ++at;
    if (at < pattern.size() && pattern[at] >= '1' && pattern[at] <= '9') width = pattern[at++] - '0';
    if (at >= pattern.size() || pattern[at] != 'd')
      throw InputError("--frames", "'" + pattern + "': only %d or %0Nd (and %%) are allowed");
    std::string digits = std::to_string(frame);
    if (static_cast<int>(digits.size()) < width) digits.insert(0, width - digits.size(), zero ? '0' : ' ');
    out += digits;
    ++conversions;
    k = at;
  }
  if (conversions != 1) throw InputError("--frames", "'" + pattern + "': needs exactly one %d (or %0Nd) for the frame");
  return out;
}

std::vector<std::filesystem::path> sequenceFrames(const std::string& pattern, int max_frames) {
  std::vector<std::filesystem::path> frames;
  for (int f = 0; f < max_frames; ++f) {
    const std::filesystem::path path = formatFramePath(pattern, f);
    if (!std::filesystem::exists(path)) break;
    frames.push_back(path);
  }
  if (frames.empty()) throw InputError(formatFramePath(pattern, 0), "no such file (frame 0 of --frames '" + pattern + "')");
  return frames;
}

}  // namespace boxcast
