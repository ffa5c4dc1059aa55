// boxcast index merge INDEX.json... -o INDEX.json: joins the index files of a library's shards
// (`bake LIB/ --shard K/N`, docs/cluster/) into one index (core/pack_index.h, mergePackIndexes).
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>

#include "cli_common.h"
#include "core/input_error.h"
#include "core/pack_index.h"

namespace boxcast::cli {
namespace {

struct MergeOptions {
  std::vector<std::string> inputs;
  std::string out;
};

int runMerge(const MergeOptions& o) {
  namespace fs = std::filesystem;
  // A folder (given as such, or one that is there) gets its index.json, the file scenes read.
  fs::path out = o.out;
  if (std::error_code e; !o.out.empty() && (o.out.back() == '/' || fs::is_directory(out, e))) out /= kPackIndexName;
  std::vector<fs::path> inputs(o.inputs.begin(), o.inputs.end());
  const std::vector<PackIndexEntry> entries = mergePackIndexes(inputs, out);
  writePackIndexFile(out, entries);
  std::printf("merged %zu pack%s from %zu index%s into %s\n", entries.size(), entries.size() == 1 ? "" : "s",
              inputs.size(), inputs.size() == 1 ? "" : "es", out.string().c_str());
  return 0;
}

}  // namespace

Runner addIndexCommand(CLI::App& app) {
  CLI::App* index = app.add_subcommand("index", "work on pack indexes (index.json, core/pack_index.h)");
  index->require_subcommand(1);
  auto o = std::make_shared<MergeOptions>();
  CLI::App* merge = index->add_subcommand(
      "merge",
      "join index files (a library's shards: bake LIB/ --shard K/N) into one; each pack's folder is made "
      "relative to the output's folder, which must hold them all; a pack named in several inputs must be the "
      "same in each");
  merge->add_option("indexes", o->inputs, "index files to join (PACK/index.shard-K-of-N.json, PACK/index.json)")
      ->required();
  merge->add_option("-o,--out", o->out, "the merged index (a folder: its index.json)")->required();
  auto runners = std::make_shared<std::map<std::string, Runner>>();
  (*runners)["merge"] = [o] { return runMerge(*o); };
  return [index, runners]() {
    for (CLI::App* sub : index->get_subcommands()) return runners->at(sub->get_name())();
    return 2;
  };
}

}  // namespace boxcast::cli
