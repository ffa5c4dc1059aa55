// The real-mesh corpus: models no one here made (animals, figures, a knot, scanned objects), from
// Debian's libcgal-demo, whose data.tar.gz ships CGAL's mesh collection (data/meshes/*.off). The
// tests, `bench accuracy --meshes corpus` and the bake report's tests measure accuracy on them:
// analytic shapes have no part thinner than a search step, real models do (legs, ears, horns).
//
// Nothing is committed: a mesh is extracted from the package's archive on first use into a cache
// folder and read from there afterwards.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace boxcast {

// The archive libcgal-demo installs.
inline constexpr const char* kCorpusArchive = "/usr/share/doc/libcgal-demo/data.tar.gz";

// The closed corpus the accuracy bounds hold on: armadillo, ChineseDragon-10kv (6 boundary edges:
// a small hole), camel, elephant, homer, cactus, knot1, man.
const std::vector<std::string>& corpusMeshes();
// Meshes with open boundaries (holes, open seams): elephant-with-holes, mech-holes-shark.
const std::vector<std::string>& openCorpusMeshes();
bool isCorpusMesh(const std::string& name);

// The OFF file of corpus mesh `name`, extracted into `cache` (created if missing) unless it is
// there already. Throws InputError naming the archive when the package is missing or the archive
// has no such mesh. Safe to call from several processes: each extracts to a temporary name and
// renames it into place.
std::filesystem::path corpusMeshPath(const std::string& name, const std::filesystem::path& cache);

// The cache folder when the caller has none: $BOXCAST_CORPUS_DIR, else boxcast_corpus under the
// system temp folder.
std::filesystem::path defaultCorpusCache();

}  // namespace boxcast
