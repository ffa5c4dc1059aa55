// libpng prints its own "libpng error: ..." line to stderr before OpenImageIO reports a damaged
// PNG, which breaks the rule of one error line per bad input; so a PNG's chunk structure and CRCs
// are checked first and a damaged file is refused with one message of ours.
#pragma once

#include <filesystem>

namespace boxcast {

// Throws InputError naming `path` when it starts with the PNG signature but a chunk runs past the
// end of the file, fails its CRC, or IEND is missing. Other files pass (their reader decides).
void checkPngStructure(const std::filesystem::path& path);

}  // namespace boxcast
