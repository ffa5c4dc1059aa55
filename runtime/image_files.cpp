#include "runtime/image_files.h"

#include <memory>
#include <system_error>

#include "core/image_codec.h"
#include "core/input_error.h"

namespace boxcast {
namespace {

void writeImage(const std::filesystem::path& path, const ImageFormat& format, const void* pixels) {
  // The format comes from the final name's extension, so the temporary name keeps it too (tidier).
  std::filesystem::path tmp = path;
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "." + std::string&&.
  std::string name = ".";
  name += path.stem().string();
  name += ".partial";
  name += path.extension().string();
  tmp.replace_filename(name);
  try {
    imageCodec().write(path, tmp, format, format.sample, pixels);
  } catch (const ImageCodecError& e) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    if (e.unknownFormat()) throw InputError(path, std::string("cannot write this image format (") + e.what() + ")");
    throw InputError(path, std::string("cannot write image: ") + e.what());
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw InputError(path, "cannot write image: " + ec.message());
}

}  // namespace

void writeColorImage(const std::filesystem::path& path, const ColorImage& image) {
  writeImage(path, ImageFormat{int(image.width), int(image.height), 4, SampleType::UInt8, {}}, image.rgba.data());
}

void writeDepthImage(const std::filesystem::path& path, uint32_t width, uint32_t height,
                     const std::vector<float>& depth) {
  writeImage(path, ImageFormat{int(width), int(height), 1, SampleType::Float, {"Z"}}, depth.data());
}

}  // namespace boxcast
