#include "pipeline/scene_graph_cache.h"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/atomic_file.h"
#include "common/input_file.h"
#include "graph/scene_graph_io.h"
#include "pipeline/rtk_cache.h"
#include "project/project.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace umf::pipeline {
namespace {

// A keyframes or loops file larger than this is not one the workflow wrote.
constexpr uint64_t kMaxStepFileBytes = 64ull << 30;

// What a session's scene graph reads: its folder's poses, RTK, description and every scan, by
// size and modification time (hashing the scans' bytes would read the whole survey).
std::string sessionStamp(const io::Session& s) {
  std::string text = s.folder + "|" + fileStamp(s.folder + "/session.json") + "|" +
                     fileStamp(s.folder + "/poses.txt") + "|" + fileStamp(s.rtk_path);
  for (const auto& scan : s.scan_paths) {
    text += '|';
    text += fileStamp(scan);
  }
  return project::hashText(text);
}

// The two texts below list every field of these configs by hand. A field added to one of them
// and not to its text would let the cache hand out results computed with the old value, so the
// sizes are pinned here (LP64): a new field fails the build until it is listed and the size
// updated.
static_assert(sizeof(void*) != 8 || sizeof(graph::KeyframeConfig) == 72,
              "KeyframeConfig changed: list the new field in keyframeConfigText");
static_assert(sizeof(void*) != 8 || sizeof(place::BtcConfig) == 240,
              "BtcConfig changed: list the new field in keyframeConfigText or loopConfigText");
static_assert(sizeof(void*) != 8 || sizeof(graph::LoopConfig) == 152,
              "LoopConfig changed: list the new field in loopConfigText");
static_assert(sizeof(void*) != 8 || sizeof(place::IcpConfig) == 88,
              "IcpConfig changed: list the new field in loopConfigText");

// Every value of the keyframe pass's configuration, in full precision.
std::string keyframeConfigText(const graph::KeyframeConfig& k, const place::BtcConfig& b) {
  std::ostringstream t;
  t.precision(17);
  t << k.translation_m << ',' << k.rotation_deg << ',' << k.submap_half_path_m << ','
    << k.submap_half_scans << ',' << k.submap_min_points << ',' << k.submap_max_half_scans << ','
    << k.descriptor_voxel_m << ',' << k.cloud_voxel_m << ',' << k.min_range_m << '|'
    << b.plane_voxel_m << ',' << b.plane_min_points << ',' << b.plane_max_eigenvalue << ','
    << int(b.projection) << ',' << b.projection_planes << ',' << b.plane_merge_normal_deg << ','
    << b.plane_merge_distance_m << ',' << b.ground_cell_m << ',' << b.ground_window_cells << ','
    << b.image_cell_m << ',' << b.height_bin_m << ',' << b.height_min_m << ',' << b.height_max_m
    << ',' << b.patch_cells << ',' << b.summary_min << ',' << b.nms_radius_m << ','
    << b.max_keypoints << ',' << b.triangle_neighbours << ',' << b.side_min_m << ',' << b.side_max_m
    << ',' << b.min_angle_deg;
  return t.str();
}

// Every value retrieval, descriptor verification and ICP read.
std::string loopConfigText(const place::BtcConfig& b, const graph::LoopConfig& l) {
  std::ostringstream t;
  t.precision(17);
  t << b.side_tolerance_m << ',' << b.neighbours_per_triangle << ',' << b.query_triangles << ','
    << b.height_key_weight << ',' << b.height_key_tolerance_m << ',' << b.similarity_min << ','
    << b.candidates_per_query << ',' << b.min_votes << ',' << b.gravity_aligned << ','
    << b.verify_pairs << ',' << b.vertex_tolerance_m << ',' << b.min_consistent_pairs << ','
    << b.overlap_normal_deg << ',' << b.overlap_distance_m << ',' << b.overlap_min << '|'
    << l.intra_min_separation_s << ',' << l.loops_per_query << ',' << l.sparse_min_fitness << ','
    << l.sparse_min_plane_overlap << ',' << l.proposal_min_fitness << ',' << l.intra_tolerance_m
    << ',' << l.intra_tolerance_rate << ',' << l.max_tilt_deg << '|' << l.icp.max_iterations << ','
    << l.icp.max_distance_start_m << ',' << l.icp.max_distance_end_m << ',' << l.icp.normal_voxel_m
    << ',' << l.icp.normal_min_points << ',' << l.icp.normal_max_curvature << ','
    << l.icp.max_source_points << ',' << l.icp.min_fitness << ',' << l.icp.max_rmse_m << ','
    << l.icp.sigma_floor_m << ',' << l.icp.convergence_m;
  return t.str();
}

// Whether any prepare step has written keyframes here: without them there is nothing to take,
// and the keys, which stat every scan of every session, need not be computed.
bool holdsKeyframes(const std::string& cache_dir) {
  std::error_code ec;
  for (fs::directory_iterator it(cache_dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.starts_with("keyframes-") && name.ends_with(".bin")) return true;
  }
  return false;
}

std::string loopSetIndexPath(const std::string& cache_dir, const std::string& key) {
  return cache_dir + "/loops-" + key + ".json";
}

}  // namespace

std::string keyframesKey(const io::Session& session, const RunOptions& options) {
  const auto& sg = options.scene_graph;
  return project::hashText("keyframes-v1|" + std::to_string(session.info.id) + "|" +
                           sessionStamp(session) + "|" + keyframeConfigText(sg.keyframes, sg.btc));
}

std::string keyframesPath(const std::string& cache_dir, const std::string& keyframes_key) {
  return cache_dir + "/keyframes-" + keyframes_key + ".bin";
}

std::string loopSetKey(const std::vector<std::string>& keyframes_keys, const RunOptions& options) {
  std::string text = "loops-v2";  // v2: retrieval gated on the sides in the tree
  for (const auto& key : keyframes_keys) {
    text += '|';
    text += key;
  }
  text += '|';
  text += loopConfigText(options.scene_graph.btc, options.scene_graph.loops);
  return project::hashText(text);
}

Expected<graph::KeyframeSet> readSessionKeyframes(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec))
    return fail(ErrorCode::FileNotFound, "a prepare step's keyframes are missing", path);
  auto bytes = readWholeFile(path, kMaxStepFileBytes);
  if (!bytes) return tl::unexpected(bytes.error());
  auto set = graph::decodeKeyframes(*bytes, path);
  if (set && set->by_session.size() != 1)
    return fail(ErrorCode::BadValue, "holds the keyframes of more than one session", path);
  return set;
}

Expected<graph::LoopDetection> readLoopSlices(const std::vector<std::string>& paths,
                                              size_t keyframe_count) {
  std::vector<graph::LoopDetection> slices;
  for (const auto& path : paths) {
    std::error_code ec;
    if (!fs::exists(path, ec))
      return fail(ErrorCode::FileNotFound, "a verify-loops step's loops are missing", path);
    auto bytes = readWholeFile(path, kMaxStepFileBytes);
    if (!bytes) return tl::unexpected(bytes.error());
    auto slice = graph::decodeLoops(*bytes, keyframe_count, path);
    if (!slice) return tl::unexpected(slice.error());
    slices.push_back(std::move(*slice));
  }
  return graph::mergeLoopSlices(std::move(slices));
}

Expected<void> recordLoopSet(const std::string& cache_dir, const std::string& loop_set_key,
                             const std::vector<std::string>& paths) {
  json names = json::array();
  for (const auto& path : paths) names.push_back(fs::path(path).filename().string());
  const json index = {{"key", loop_set_key}, {"slices", names}};
  return writeFileAtomically(loopSetIndexPath(cache_dir, loop_set_key), index.dump(1) + "\n");
}

std::optional<Expected<graph::SceneGraphResult>> cachedSceneGraph(
    const std::vector<io::Session>& sessions, const RunOptions& options,
    const std::string& cache_dir, const rtk::OwnFrameRtk* own_rtk, ProgressSink& progress) {
  if (cache_dir.empty() || sessions.empty() || !holdsKeyframes(cache_dir)) return std::nullopt;
  std::vector<std::string> keys, kf_paths;
  std::error_code ec;
  for (const auto& s : sessions) {
    keys.push_back(keyframesKey(s, options));
    kf_paths.push_back(keyframesPath(cache_dir, keys.back()));
    if (!fs::exists(kf_paths.back(), ec)) return std::nullopt;
  }
  const std::string set_key = loopSetKey(keys, options);
  std::ifstream in(loopSetIndexPath(cache_dir, set_key));
  if (!in) return std::nullopt;
  const json index = json::parse(in, nullptr, false);
  const std::string index_path = loopSetIndexPath(cache_dir, set_key);
  if (index.is_discarded() || !index.is_object() || index.value("key", "") != set_key ||
      !index.contains("slices") || !index["slices"].is_array())
    return fail(ErrorCode::BadValue, "not a loop-set record of this cache", index_path);
  std::vector<std::string> slice_paths;
  for (const auto& name : index["slices"]) {
    if (!name.is_string() || name.get<std::string>().find('/') != std::string::npos)
      return fail(ErrorCode::BadValue, "a slice is not a file name", index_path);
    slice_paths.push_back(cache_dir + "/steps/" + name.get<std::string>());
  }
  std::vector<graph::KeyframeSet> per_session;
  for (const auto& path : kf_paths) {
    auto set = readSessionKeyframes(path);
    if (!set) return tl::unexpected(set.error());
    per_session.push_back(std::move(*set));
  }
  auto keyframes = graph::joinKeyframeSets(std::move(per_session));
  auto loops = readLoopSlices(slice_paths, keyframes.keyframes.size());
  if (!loops) return tl::unexpected(loops.error());
  return graph::sceneGraphFrom(sessions, std::move(keyframes), std::move(*loops),
                               sceneGraphConfig(options), options.loop_overrides, progress,
                               own_rtk);
}

}  // namespace umf::pipeline
