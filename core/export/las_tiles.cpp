#include "export/las_tiles.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/atomic_file.h"
#include "common/json_input.h"
#include "export/las_merge.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace umf::exporter {
namespace {

constexpr size_t kBlockBytes = size_t(4) << 20;
constexpr size_t kFlushBytes = size_t(256) << 10;  ///< a tile's records kept before appending

int32_t int32At(const char* record, size_t at) {
  int32_t v;
  std::memcpy(&v, record + at, sizeof v);
  return v;
}

// One tile being filled: its records go to a temporary file (the header written last).
struct OpenTile {
  LasTile tile;
  LasTally tally;
  std::string records_path, pending;
};

std::string tileName(int64_t ix, int64_t iy, double cell_m) {
  char name[96];
  std::snprintf(name, sizeof name, "tile_%.0f_%.0f.las", double(ix) * cell_m, double(iy) * cell_m);
  return name;
}

Expected<void> flush(OpenTile& t) {
  if (t.pending.empty()) return {};
  std::FILE* f = std::fopen(t.records_path.c_str(), "ab");
  if (!f) return fail(ErrorCode::WriteFailed, "cannot write a tile's points", t.records_path);
  const bool ok = std::fwrite(t.pending.data(), 1, t.pending.size(), f) == t.pending.size();
  if (std::fclose(f) != 0 || !ok)
    return fail(ErrorCode::WriteFailed, "cannot write a tile's points", t.records_path);
  t.pending.clear();
  return {};
}

// The tile file: the header with the tile's tally, then its records.
Expected<void> finish(OpenTile& t, const LasHead& like, const std::string& folder) {
  if (auto ok = flush(t); !ok) return ok;
  auto file = AtomicFile::create(folder + "/" + t.tile.file);
  if (!file) return tl::unexpected(file.error());
  const std::string header = lasHeadFor(like, t.tally);
  std::FILE* out = (*file)->stream();
  if (std::fwrite(header.data(), 1, header.size(), out) != header.size())
    return fail(ErrorCode::WriteFailed, "cannot write a tile's header", (*file)->path());
  std::ifstream in(t.records_path, std::ios::binary);
  std::vector<char> block(kBlockBytes);
  while (in.read(block.data(), std::streamsize(block.size())) || in.gcount() > 0) {
    const size_t n = size_t(in.gcount());
    if (std::fwrite(block.data(), 1, n, out) != n)
      return fail(ErrorCode::WriteFailed, "cannot write a tile's points", (*file)->path());
  }
  if (auto ok = (*file)->commit(); !ok) return ok;
  std::error_code ec;
  fs::remove(t.records_path, ec);
  return {};
}

// Routes one input's records to their tiles.
Expected<void> routeRecords(const LasHead& h, double cell_m, const std::string& scratch,
                            std::map<std::pair<int64_t, int64_t>, OpenTile>& tiles) {
  std::ifstream in(h.path, std::ios::binary);
  in.seekg(std::streamoff(h.point_offset));
  const size_t per_block = std::max<size_t>(1, kBlockBytes / h.record_length);
  std::vector<char> block(per_block * h.record_length);
  const size_t source_at = h.format >= 6 ? 20 : 18, return_at = 14;
  const int return_mask = h.format >= 6 ? 0x0f : 0x07;
  for (uint64_t left = h.count; left > 0;) {
    const size_t n = size_t(std::min<uint64_t>(left, per_block));
    if (!in.read(block.data(), std::streamsize(n * h.record_length)))
      return fail(ErrorCode::Truncated, "truncated point records", h.path);
    for (size_t r = 0; r < n; ++r) {
      const char* record = block.data() + r * h.record_length;
      double xyz[3];
      for (int k = 0; k < 3; ++k)
        xyz[k] = double(int32At(record, 4 * size_t(k))) * h.scale[k] + h.offset[k];
      const std::pair<int64_t, int64_t> cell{int64_t(std::floor(xyz[0] / cell_m)),
                                             int64_t(std::floor(xyz[1] / cell_m))};
      auto [it, added] = tiles.try_emplace(cell);
      OpenTile& t = it->second;
      if (added) {
        t.tile.ix = cell.first, t.tile.iy = cell.second;
        t.tile.file = tileName(cell.first, cell.second, cell_m);
        t.records_path = scratch + "/" + t.tile.file + ".records";
      }
      t.pending.append(record, h.record_length);
      ++t.tally.count;
      const int ret = uint8_t(record[return_at]) & return_mask;
      if (ret >= 1 && ret <= 15) ++t.tally.by_return[ret - 1];
      for (int k = 0; k < 3; ++k) {
        t.tally.bounds[2 * k] = std::max(t.tally.bounds[2 * k], xyz[k]);
        t.tally.bounds[2 * k + 1] = std::min(t.tally.bounds[2 * k + 1], xyz[k]);
      }
      uint16_t source;
      std::memcpy(&source, record + source_at, sizeof source);
      ++t.tile.points_per_source[source];
      if (t.pending.size() >= kFlushBytes)
        if (auto ok = flush(t); !ok) return ok;
    }
    left -= n;
  }
  return {};
}

json indexJson(const LasTileSet& set) {
  json tiles = json::array();
  for (const auto& t : set.tiles) {
    json sources = json::object();
    for (const auto& [id, n] : t.points_per_source) sources[std::to_string(id)] = n;
    tiles.push_back({{"file", t.file},
                     {"cell", {t.ix, t.iy}},
                     {"min", {t.min[0], t.min[1], t.min[2]}},
                     {"max", {t.max[0], t.max[1], t.max[2]}},
                     {"points", t.points},
                     {"points_per_source", sources}});
  }
  return {{"format", "uav-mapfusion LAS tile set"},
          {"version", 1},
          {"cell_m", set.cell_m},
          {"points", set.points},
          {"tiles", tiles}};
}

}  // namespace

Expected<LasTileSet> writeLasTileSet(const std::vector<std::string>& inputs,
                                     const std::string& folder, double cell_m) {
  if (inputs.empty()) return fail(ErrorCode::InvalidArgument, "no map parts to tile", folder);
  if (!(cell_m >= 1.0 && cell_m <= 1e6))
    return fail(ErrorCode::InvalidArgument, "the tile size must be 1 m to 1000 km", folder);
  auto read = readLasHeads(inputs);
  if (!read) return tl::unexpected(read.error());
  const std::vector<LasHead>& heads = *read;
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) return fail(ErrorCode::WriteFailed, "cannot create the tile folder", folder);
  const std::string scratch = folder + "/.records";
  fs::remove_all(scratch, ec);
  fs::create_directories(scratch, ec);
  std::map<std::pair<int64_t, int64_t>, OpenTile> open;
  for (const auto& h : heads)
    if (auto ok = routeRecords(h, cell_m, scratch, open); !ok) {
      fs::remove_all(scratch, ec);
      return tl::unexpected(ok.error());
    }
  LasTileSet set;
  set.cell_m = cell_m;
  for (auto& [cell, t] : open) {
    if (auto ok = finish(t, heads.front(), folder); !ok) {
      fs::remove_all(scratch, ec);
      return tl::unexpected(ok.error());
    }
    t.tile.points = t.tally.count;
    for (int k = 0; k < 3; ++k)
      t.tile.max[k] = t.tally.bounds[2 * k], t.tile.min[k] = t.tally.bounds[2 * k + 1];
    set.points += t.tile.points;
    set.tiles.push_back(t.tile);
  }
  fs::remove_all(scratch, ec);
  std::sort(set.tiles.begin(), set.tiles.end(), [](const LasTile& a, const LasTile& b) {
    return a.iy != b.iy ? a.iy < b.iy : a.ix < b.ix;
  });
  if (auto ok = writeFileAtomically(folder + "/index.json", indexJson(set).dump(1) + "\n"); !ok)
    return tl::unexpected(ok.error());
  return set;
}

Expected<LasTileSet> readLasTileIndex(const std::string& folder) {
  const std::string path = folder + "/index.json";
  auto j = readJsonObjectFile(path);
  if (!j) return tl::unexpected(j.error());
  try {
    LasTileSet set;
    set.cell_m = j->at("cell_m").get<double>();
    set.points = j->at("points").get<uint64_t>();
    uint64_t sum = 0;
    for (const auto& t : j->at("tiles")) {
      LasTile tile;
      tile.file = t.at("file").get<std::string>();
      if (tile.file.empty() || tile.file.find('/') != std::string::npos || tile.file[0] == '.')
        return fail(ErrorCode::BadValue, "a tile's file is not a name in the folder", path);
      tile.ix = t.at("cell").at(0).get<int64_t>(), tile.iy = t.at("cell").at(1).get<int64_t>();
      for (int k = 0; k < 3; ++k)
        tile.min[k] = t.at("min").at(k).get<double>(),
        tile.max[k] = t.at("max").at(k).get<double>();
      tile.points = t.at("points").get<uint64_t>();
      for (const auto& [id, n] : t.at("points_per_source").items()) {
        const unsigned long source = std::stoul(id);
        if (source > 65535) return fail(ErrorCode::BadValue, "a source id over 65535", path);
        tile.points_per_source[uint16_t(source)] = n.get<uint64_t>();
      }
      sum += tile.points;
      set.tiles.push_back(std::move(tile));
    }
    if (sum != set.points)
      return fail(ErrorCode::BadValue, "the tiles' points do not add up to the total", path);
    return set;
  } catch (const std::exception& e) {
    return fail(ErrorCode::BadValue, std::string("not a tile index: ") + e.what(), path);
  }
}

}  // namespace umf::exporter
