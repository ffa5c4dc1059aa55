// The page a person reviews a library on (`inspect LIBRARY/ --html report.html`): one
// self-contained HTML file (images inlined as data: URIs, CSS and script inline, nothing fetched)
// with a card per pack of the library's index.json (core/pack_index.h). A card shows the impostor,
// the mesh and their difference from three views (tools/contact_sheet.h), each representation's
// bake report figures with those short of the bar (core/accuracy_bar.h) marked, and the source: its
// format, triangles, materials and clips. The cards sort by worst IoU or worst colour error, worst
// first (the buttons, or `#sort=iou` / `#sort=color` in the URL).
#pragma once

#include <filesystem>

namespace boxcast::cli {

// The views each card shows, and their size in pixels.
inline constexpr int kReportImage = 128;

// Writes the page of the library at `library` to `out` atomically (a temporary file, then a
// rename). Throws InputError naming the file when `library` has no index.json, the index is
// malformed, or a pack or its source mesh cannot be read; nothing is written then. Returns 0, or
// validationStatus's 1 (nothing written) when the validation layers reported.
int writeLibraryReport(const std::filesystem::path& library, const std::filesystem::path& out);

}  // namespace boxcast::cli
