#include "baker/mesh_corpus.h"

#include <algorithm>
#include <cstdlib>
#include <unistd.h>

#include "core/input_error.h"

namespace boxcast {

namespace fs = std::filesystem;

const std::vector<std::string>& corpusMeshes() {
  static const std::vector<std::string> names = {"armadillo", "ChineseDragon-10kv", "camel", "elephant",
                                                 "homer",     "cactus",             "knot1", "man"};
  return names;
}

const std::vector<std::string>& openCorpusMeshes() {
  static const std::vector<std::string> names = {"elephant-with-holes", "mech-holes-shark"};
  return names;
}

bool isCorpusMesh(const std::string& name) {
  const auto has = [&](const std::vector<std::string>& v) { return std::find(v.begin(), v.end(), name) != v.end(); };
  return has(corpusMeshes()) || has(openCorpusMeshes());
}

fs::path corpusMeshPath(const std::string& name, const fs::path& cache) {
  if (!isCorpusMesh(name)) throw InputError(name, "is not a corpus mesh");
  const fs::path file = cache / (name + ".off");
  if (fs::exists(file)) return file;
  if (!fs::exists(kCorpusArchive))
    throw InputError(kCorpusArchive, "missing: the real-mesh corpus needs Debian's libcgal-demo package");
  fs::create_directories(cache);
  // tar writes the member to stdout; the temporary name keeps a half-extracted file from ever
  // being taken for a whole one.
  const fs::path tmp = cache / (name + ".off.tmp" + std::to_string(::getpid()));
  const std::string command = "tar -xzf '" + std::string(kCorpusArchive) + "' -O 'data/meshes/" + name + ".off' > '" +
                              tmp.string() + "' 2>/dev/null";
  if (std::system(command.c_str()) != 0 || !fs::exists(tmp) || fs::file_size(tmp) == 0) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw InputError(kCorpusArchive, "has no data/meshes/" + name + ".off");
  }
  fs::rename(tmp, file);
  return file;
}

fs::path defaultCorpusCache() {
  if (const char* dir = std::getenv("BOXCAST_CORPUS_DIR"); dir && *dir) return dir;
  return fs::temp_directory_path() / "boxcast_corpus";
}

}  // namespace boxcast
