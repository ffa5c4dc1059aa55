#include "core/pack_index.h"

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "core/accuracy_bar.h"
#include "core/input_error.h"

namespace boxcast {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr const char* kFormat = "boxcast pack index";
constexpr int kVersion = 1;

// A field of an entry, checked for its type; `where` names it in the error ("packs[2].name").
const json& field(const fs::path& file, const json& object, const std::string& where, const char* key,
                  json::value_t type) {
  const auto it = object.find(key);
  if (it == object.end()) throw InputError(file, "field '" + where + "." + key + "': missing");
  const bool number = type == json::value_t::number_float && it->is_number();
  if (!number && it->type() != type) throw InputError(file, "field '" + where + "." + key + "': wrong type");
  return *it;
}

// The first field in which two entries of one name differ ("settings", "report.cube"), or "".
std::string differingField(const PackIndexEntry& a, const PackIndexEntry& b) {
  if (a.folder != b.folder) return "folder";
  if (a.source != b.source) return "source";
  if (a.settings != b.settings) return "settings";
  if (a.automatic != b.automatic) return "auto";
  if (a.meets_bar != b.meets_bar) return "meets_bar";
  if (a.report.size() != b.report.size()) return "report";
  for (size_t k = 0; k < a.report.size(); ++k) {
    const RepresentationReport &x = a.report[k], &y = b.report[k];
    if (x.representation != y.representation || x.silhouette_iou != y.silhouette_iou ||
        x.hole_fraction != y.hole_fraction || x.median_depth_error != y.median_depth_error ||
        x.lost_surface_fraction != y.lost_surface_fraction || x.color_error != y.color_error)
      return "report." + x.representation;
  }
  return "";
}

}  // namespace

PackIndexEntry packIndexEntry(const std::string& name, const std::string& folder, const PackManifest& manifest) {
  PackIndexEntry e;
  e.name = name;
  e.folder = folder;
  e.source = manifest.source_mesh;
  e.settings = manifest.settings;
  e.report = manifest.report;
  const bool planar = reportFor(e.report, "planar") != nullptr, cube = reportFor(e.report, "cube") != nullptr;
  e.automatic = automaticRepresentation(manifest.report, planar || !cube, cube);
  const RepresentationReport* drawn = reportFor(e.report, e.automatic);
  e.meets_bar = drawn == nullptr || meetsAccuracyBar(*drawn);
  return e;
}

std::vector<PackIndexEntry> readPackIndex(const fs::path& dir) { return readPackIndexFile(dir / kPackIndexName); }

std::vector<PackIndexEntry> readPackIndexFile(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file, fs::exists(file) ? "cannot read" : "no such file (not a folder of packs?)");
  json root;
  try {
    root = json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(file, std::string("malformed JSON: ") + e.what());
  }
  if (!root.is_object() || root.value("format", "") != kFormat)
    throw InputError(file, std::string("not a pack index (field 'format' is not \"") + kFormat + "\")");
  if (!root.contains("version") || root["version"] != kVersion)
    throw InputError(file, "field 'version': expected " + std::to_string(kVersion));
  const json& packs = field(file, root, "index", "packs", json::value_t::array);
  std::vector<PackIndexEntry> entries;
  std::set<std::string> names;
  for (size_t i = 0; i < packs.size(); ++i) {
    const std::string where = "packs[" + std::to_string(i) + "]";
    if (!packs[i].is_object()) throw InputError(file, "field '" + where + "': expected an object");
    PackIndexEntry e;
    e.name = field(file, packs[i], where, "name", json::value_t::string).get<std::string>();
    e.folder = field(file, packs[i], where, "folder", json::value_t::string).get<std::string>();
    e.source = field(file, packs[i], where, "source", json::value_t::string).get<std::string>();
    e.settings = field(file, packs[i], where, "settings", json::value_t::string).get<std::string>();
    e.automatic = field(file, packs[i], where, "auto", json::value_t::string).get<std::string>();
    e.meets_bar = field(file, packs[i], where, "meets_bar", json::value_t::boolean).get<bool>();
    if (e.name.empty()) throw InputError(file, "field '" + where + ".name': empty");
    const fs::path folder(e.folder);
    if (e.folder.empty() || folder.is_absolute() ||
        std::any_of(folder.begin(), folder.end(), [](const fs::path& part) { return part == ".."; }))
      throw InputError(file, "field '" + where + ".folder': expected a folder inside the index's folder");
    if (!names.insert(e.name).second) throw InputError(file, "field '" + where + ".name': '" + e.name + "' twice");
    const json& report = field(file, packs[i], where, "report", json::value_t::object);
    for (const auto& [representation, r] : report.items()) {
      const std::string at = where + ".report." + representation;
      if (!r.is_object()) throw InputError(file, "field '" + at + "': expected an object");
      RepresentationReport rep;
      rep.representation = representation;
      rep.view_count = 1;  // summarised: checked
      rep.silhouette_iou = field(file, r, at, "silhouette_iou", json::value_t::number_float).get<double>();
      rep.hole_fraction = field(file, r, at, "hole_fraction", json::value_t::number_float).get<double>();
      rep.median_depth_error = field(file, r, at, "median_depth_error", json::value_t::number_float).get<double>();
      rep.lost_surface_fraction = field(file, r, at, "lost_surface_fraction", json::value_t::number_float).get<double>();
      // Optional: indexes written before the colour error was measured lack it.
      if (r.contains("color_error")) rep.color_error = field(file, r, at, "color_error", json::value_t::number_float).get<double>();
      e.report.push_back(rep);
    }
    // Planar first, as a manifest lists them (JSON objects keep no order).
    std::stable_sort(e.report.begin(), e.report.end(), [](const RepresentationReport& a, const RepresentationReport& b) {
      return a.representation == "planar" && b.representation != "planar";
    });
    entries.push_back(std::move(e));
  }
  return entries;
}

void writePackIndex(const fs::path& dir, std::vector<PackIndexEntry> entries) {
  writePackIndexFile(dir / kPackIndexName, std::move(entries));
}

void writePackIndexFile(const fs::path& file, std::vector<PackIndexEntry> entries) {
  std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  json packs = json::array();
  for (const PackIndexEntry& e : entries) {
    json report = json::object();
    for (const RepresentationReport& r : e.report)
      report[r.representation] = {{"silhouette_iou", r.silhouette_iou},
                                  {"hole_fraction", r.hole_fraction},
                                  {"median_depth_error", r.median_depth_error},
                                  {"lost_surface_fraction", r.lost_surface_fraction},
                                  {"color_error", r.color_error}};
    packs.push_back({{"name", e.name},
                     {"folder", e.folder},
                     {"source", e.source},
                     {"settings", e.settings},
                     {"auto", e.automatic},
                     {"meets_bar", e.meets_bar},
                     {"report", report}});
  }
  const json root = {{"format", kFormat}, {"version", kVersion}, {"packs", packs}};
  const fs::path dir = file.parent_path();
  if (!dir.empty()) fs::create_directories(dir);
  const fs::path tmp = dir / (file.filename().string() + ".tmp-" + std::to_string(::getpid()));
  {
    std::ofstream out(tmp);
    out << root.dump(2) << "\n";
    if (!out.flush()) {
      std::error_code ignored;
      fs::remove(tmp, ignored);
      throw InputError(file, "cannot write");
    }
  }
  fs::rename(tmp, file);
}

std::vector<PackIndexEntry> mergePackIndexes(const std::vector<fs::path>& inputs, const fs::path& out_file) {
  const fs::path out_dir = fs::absolute(out_file).lexically_normal().parent_path();
  struct Merged {
    PackIndexEntry entry;
    fs::path from;  // the input it came from, for the error naming both
  };
  std::map<std::string, Merged> by_name;
  std::map<std::string, const Merged*> by_folder;
  for (const fs::path& input : inputs) {
    const fs::path in_dir = fs::absolute(input).lexically_normal().parent_path();
    for (PackIndexEntry& e : readPackIndexFile(input)) {
      const fs::path folder = (in_dir / e.folder).lexically_normal().lexically_relative(out_dir);
      if (folder.empty() || folder == "." || *folder.begin() == "..")
        throw InputError(input, "pack '" + e.name + "' (folder '" + e.folder + "') is outside " + out_dir.string() +
                                    ", the merged index's folder (merge into a folder that holds every shard)");
      e.folder = folder.generic_string();
      const auto [it, added] = by_name.try_emplace(e.name, Merged{e, input});
      if (!added) {
        const std::string differs = differingField(it->second.entry, e);
        if (differs.empty()) continue;  // the same pack listed twice (a shard run again)
        throw InputError(input, "pack '" + e.name + "' differs from the pack of that name in " +
                                    it->second.from.string() + " (field '" + differs + "')");
      }
      const auto [at, fresh] = by_folder.try_emplace(e.folder, &it->second);
      if (!fresh)
        throw InputError(input, "pack '" + e.name + "' has the folder '" + e.folder + "' of pack '" +
                                    at->second->entry.name + "' in " + at->second->from.string());
    }
  }
  std::vector<PackIndexEntry> entries;
  for (auto& [name, merged] : by_name) entries.push_back(std::move(merged.entry));
  return entries;
}

std::optional<fs::path> findInPackIndex(const fs::path& dir, const std::string& name) {
  for (const PackIndexEntry& e : readPackIndex(dir))
    if (e.name == name) return dir / e.folder;
  return std::nullopt;
}

}  // namespace boxcast
