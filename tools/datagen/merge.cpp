// Shards are checked against their metadata (seed, settings, shard index/count), then streamed in
// shard order; the output metadata is the shared one without "shard".
#include "datagen/merge.hpp"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "datagen/config.hpp"
#include "dataset/dataset.hpp"

namespace pushgn::datagen {

using nlohmann::json;

namespace {

struct ShardFile {
  std::string path;
  std::uint64_t index = 0, count = 1;
  json metadata;  // without "shard"
  std::uint32_t format_version = 1;
};

std::string first_difference(const json& a, const json& b) {
  for (const auto& [key, value] : a.items()) {
    if (!b.contains(key) || b[key] != value) return key;
  }
  for (const auto& [key, value] : b.items()) {
    if (!a.contains(key)) return key;
  }
  return "";
}

std::uint64_t shard_field(const json& meta, const char* key, const std::string& path) {
  const auto& shard = meta["shard"];
  if (!shard.is_object() || !shard.contains(key) || !shard[key].is_number_unsigned()) {
    throw Error(path + ": metadata \"shard\" lacks an unsigned \"" + std::string(key) + "\"");
  }
  return shard[key].get<std::uint64_t>();
}

std::uint64_t unsigned_field(const json& meta, const char* key, const std::string& path) {
  if (!meta.contains(key) || !meta[key].is_number_unsigned()) {
    throw Error(path + ": metadata lacks \"" + std::string(key) + "\" (not made by pushgn datagen?)");
  }
  return meta[key].get<std::uint64_t>();
}

void copy_checked(const ShardFile& shard, std::uint64_t scenes, std::uint64_t pushes, data::Writer& writer,
                  MergeReport& report) {
  const Shard range{shard.index, shard.count};
  const std::uint64_t first = range.first_scene(scenes), end = range.end_scene(scenes);
  data::Reader reader(shard.path);
  const std::string where =
      shard.path + " (shard " + std::to_string(shard.index + 1) + "/" + std::to_string(shard.count) + ")";
  if (reader.pushes() != (end - first) * pushes) {
    throw Error(where + ": holds " + std::to_string(reader.pushes()) + " pushes, its " + std::to_string(end - first) +
                " scenes need " + std::to_string((end - first) * pushes) + " (an incomplete shard?)");
  }
  data::Sample s;
  for (std::uint64_t i = 0; reader.next(s); ++i) {
    if (s.info.scene != first + i / pushes || s.info.push_index != i % pushes) {
      throw Error(where + ": push " + std::to_string(i) + " is scene " + std::to_string(s.info.scene) + " push " +
                  std::to_string(s.info.push_index) + ", expected scene " + std::to_string(first + i / pushes) +
                  " push " + std::to_string(i % pushes));
    }
    writer.write(s);
    ++report.pushes;
  }
  report.scenes += end - first;
}

}  // namespace

MergeReport merge_shards(const std::vector<std::string>& inputs, const std::string& out) {
  if (inputs.empty()) throw Error("merge needs at least one input");
  if (std::filesystem::exists(out)) throw Error(out + ": already exists");
  json common_identity;
  std::vector<ShardFile> shards;
  for (const std::string& path : inputs) {
    const data::Reader reader(path);
    json meta = json::parse(reader.metadata_json());
    ShardFile f{path, 0, 1, {}, reader.format_version()};
    if (meta.contains("shard")) {
      f.index = shard_field(meta, "index", path);
      f.count = shard_field(meta, "count", path);
      meta.erase("shard");
    }
    json identity = meta;  // shards of one generation written by different pushgn versions merge
    drop_writer_version(identity);
    f.metadata = meta;
    if (shards.empty()) {
      common_identity = identity;
    } else if (identity != common_identity) {
      throw Error(path + ": not from the same generation as " + inputs[0] + " (metadata \"" +
                  first_difference(identity, common_identity) + "\" differs)");
    }
    if (!shards.empty() && f.format_version != shards[0].format_version) {
      throw Error(path + ": dataset format version " + std::to_string(f.format_version) + ", " + inputs[0] +
                  " is version " + std::to_string(shards[0].format_version));
    }
    if (!shards.empty() && f.count != shards[0].count) {
      throw Error(path + ": shard of " + std::to_string(f.count) + ", " + inputs[0] + " is a shard of " +
                  std::to_string(shards[0].count));
    }
    if (f.index >= f.count) throw Error(path + ": shard index out of range");
    shards.push_back(f);
  }
  const std::uint64_t count = shards[0].count;
  std::vector<const ShardFile*> by_index(count, nullptr);
  for (const ShardFile& f : shards) {
    if (by_index[f.index])
      throw Error(f.path + ": shard " + std::to_string(f.index + 1) + "/" + std::to_string(count) + " given twice");
    by_index[f.index] = &f;
  }
  for (std::uint64_t k = 0; k < count; ++k) {
    if (!by_index[k]) throw Error("shard " + std::to_string(k + 1) + "/" + std::to_string(count) + " is missing");
  }
  // The output's metadata is shard 1's (which pushgn version wrote it, if the parts differ), so
  // the same parts give the same bytes in any order.
  const json& common = by_index[0]->metadata;
  const std::uint64_t scenes = unsigned_field(common, "scenes", by_index[0]->path);
  const std::uint64_t pushes = unsigned_field(common, "pushes_per_scene", by_index[0]->path);

  const std::string partial = out + ".partial";
  MergeReport report;
  report.shards = count;
  try {
    data::Writer writer(partial, common.dump(), by_index[0]->format_version);
    for (const ShardFile* f : by_index) copy_checked(*f, scenes, pushes, writer, report);
    writer.close();
  } catch (...) {
    std::remove(partial.c_str());
    throw;
  }
  std::filesystem::rename(partial, out);
  return report;
}

}  // namespace pushgn::datagen
