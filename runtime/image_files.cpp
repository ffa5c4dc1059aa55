#include "runtime/image_files.h"

#include <memory>
#include <system_error>

#include <OpenImageIO/imageio.h>

#include "core/input_error.h"

namespace boxcast {
namespace {

void writeImage(const std::filesystem::path& path, const OIIO::ImageSpec& spec, const void* pixels) {
  // Keep the extension on the temporary name: OpenImageIO picks the format from it.
  std::filesystem::path tmp = path;
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "." + std::string&&.
  std::string name = ".";
  name += path.stem().string();
  name += ".partial";
  name += path.extension().string();
  tmp.replace_filename(name);
  auto out = OIIO::ImageOutput::create(path.string());
  if (!out) throw InputError(path, "cannot write this image format (" + OIIO::geterror() + ")");
  if (!out->open(tmp.string(), spec) || !out->write_image(spec.format, pixels) || !out->close()) {
    std::string why = out->geterror();
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw InputError(path, "cannot write image: " + why);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw InputError(path, "cannot write image: " + ec.message());
}

}  // namespace

void writeColorImage(const std::filesystem::path& path, const ColorImage& image) {
  OIIO::ImageSpec spec(int(image.width), int(image.height), 4, OIIO::TypeDesc::UINT8);
  writeImage(path, spec, image.rgba.data());
}

void writeDepthImage(const std::filesystem::path& path, uint32_t width, uint32_t height,
                     const std::vector<float>& depth) {
  OIIO::ImageSpec spec(int(width), int(height), 1, OIIO::TypeDesc::FLOAT);
  spec.channelnames = {"Z"};
  writeImage(path, spec, depth.data());
}

}  // namespace boxcast
