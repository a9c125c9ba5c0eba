#include "export/las_merge.h"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "common/atomic_file.h"

namespace umf::exporter {
namespace {

// LAS 1.4 header fields (byte offsets, R15 table 3).
constexpr size_t kHeaderSize = 375;
constexpr size_t kPointOffsetAt = 96, kFormatAt = 104, kRecordLengthAt = 105;
constexpr size_t kScaleAt = 131, kBoundsAt = 179, kEvlrCountAt = 243;
constexpr size_t kCountAt = 247, kByReturnAt = 255;
constexpr size_t kBlockBytes = size_t(4) << 20;

template <class T>
T get(const std::string& bytes, size_t at) {
  T value;
  std::memcpy(&value, bytes.data() + at, sizeof(T));
  return value;
}

template <class T>
void put(std::string& bytes, size_t at, T value) {
  std::memcpy(bytes.data() + at, &value, sizeof(T));
}

Expected<void> appendRecords(const LasHead& input, std::FILE* out) {
  std::ifstream in(input.path, std::ios::binary);
  in.seekg(std::streamoff(input.point_offset));
  std::vector<char> block(kBlockBytes);
  uint64_t left = input.count * input.record_length;
  while (left > 0) {
    const size_t n = size_t(std::min<uint64_t>(left, block.size()));
    if (!in.read(block.data(), std::streamsize(n)))
      return fail(ErrorCode::Truncated, "truncated point records", input.path);
    if (std::fwrite(block.data(), 1, n, out) != n)
      return fail(ErrorCode::WriteFailed, "cannot write the merged points");
    left -= n;
  }
  return {};
}

// The tally a file's header states.
LasTally tallyOf(const LasHead& h) {
  LasTally t;
  t.count = h.count;
  for (int r = 0; r < 15; ++r) t.by_return[r] = get<uint64_t>(h.head, kByReturnAt + 8 * size_t(r));
  if (h.count > 0)
    for (int k = 0; k < 6; ++k) t.bounds[k] = get<double>(h.head, kBoundsAt + 8 * size_t(k));
  return t;
}

}  // namespace

Expected<LasHead> readLasHead(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(ErrorCode::FileNotFound, "cannot open the tile", path);
  LasHead input;
  input.path = path;
  input.head.resize(kHeaderSize);
  if (!in.read(input.head.data(), kHeaderSize) || input.head.compare(0, 4, "LASF") != 0)
    return fail(ErrorCode::BadHeader, "not a LAS file", path);
  if (input.head[24] != 1 || input.head[25] != 4)
    return fail(ErrorCode::UnsupportedVersion, "not LAS 1.4", path);
  if (get<uint32_t>(input.head, kEvlrCountAt) != 0)
    return fail(ErrorCode::UnsupportedVersion, "extended VLRs are not merged", path);
  input.point_offset = get<uint32_t>(input.head, kPointOffsetAt);
  input.record_length = get<uint16_t>(input.head, kRecordLengthAt);
  input.format = uint8_t(input.head[kFormatAt]) & 0x3f;  // the top bits flag compression
  input.count = get<uint64_t>(input.head, kCountAt);
  for (int k = 0; k < 3; ++k) {
    input.scale[k] = get<double>(input.head, kScaleAt + 8 * size_t(k));
    input.offset[k] = get<double>(input.head, kScaleAt + 24 + 8 * size_t(k));
  }
  if (input.point_offset < kHeaderSize || input.record_length < (input.format >= 6 ? 30 : 20))
    return fail(ErrorCode::BadHeader, "bad point offset or record length", path);
  input.head.resize(input.point_offset);
  if (!in.read(input.head.data() + kHeaderSize, input.point_offset - kHeaderSize))
    return fail(ErrorCode::Truncated, "truncated VLRs", path);
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec || size != input.point_offset + input.count * input.record_length)
    return fail(ErrorCode::Truncated,
                "the file size does not match its " + std::to_string(input.count) + " points",
                path);
  return input;
}

bool sameLasLayout(const LasHead& a, const LasHead& b) {
  return a.head.size() == b.head.size() && a.head[kFormatAt] == b.head[kFormatAt] &&
         a.record_length == b.record_length &&
         a.head.compare(kScaleAt, 48, b.head, kScaleAt, 48) == 0 &&
         a.head.compare(kHeaderSize, std::string::npos, b.head, kHeaderSize) == 0;
}

LasTally::LasTally() {
  for (int k = 0; k < 6; ++k)
    bounds[k] = k % 2 == 0 ? -std::numeric_limits<double>::infinity()
                           : std::numeric_limits<double>::infinity();
}

void LasTally::add(const LasTally& o) {
  count += o.count;
  for (int r = 0; r < 15; ++r) by_return[r] += o.by_return[r];
  if (o.count == 0) return;
  for (int k = 0; k < 6; ++k)
    bounds[k] = k % 2 == 0 ? std::max(bounds[k], o.bounds[k]) : std::min(bounds[k], o.bounds[k]);
}

std::string lasHeadFor(const LasHead& like, const LasTally& t) {
  std::string header = like.head;
  put<uint64_t>(header, kCountAt, t.count);
  for (int r = 0; r < 15; ++r) put<uint64_t>(header, kByReturnAt + 8 * size_t(r), t.by_return[r]);
  for (int k = 0; k < 6; ++k)
    put<double>(header, kBoundsAt + 8 * size_t(k), t.count > 0 ? t.bounds[k] : 0.0);
  return header;
}

Expected<std::vector<LasHead>> readLasHeads(const std::vector<std::string>& inputs) {
  std::vector<LasHead> heads;
  for (const auto& path : inputs) {
    auto head = readLasHead(path);
    if (!head) return tl::unexpected(head.error());
    if (!heads.empty() && !sameLasLayout(heads.front(), *head))
      return fail(ErrorCode::InvalidArgument,
                  "not the layout of " + heads.front().path + " (format, scale, offset, VLRs)",
                  path);
    heads.push_back(std::move(*head));
  }
  return heads;
}

Expected<LasMergeResult> mergeLas(const std::vector<std::string>& inputs,
                                  const std::string& output) {
  if (inputs.empty()) return fail(ErrorCode::InvalidArgument, "no tiles to merge", output);
  auto read = readLasHeads(inputs);
  if (!read) return tl::unexpected(read.error());
  const std::vector<LasHead>& heads = *read;
  // The merged header: counts summed, bounds over the inputs that hold points.
  LasMergeResult result;
  LasTally total;
  for (const auto& h : heads) {
    total.add(tallyOf(h));
    result.points_per_input.push_back(h.count);
  }
  result.points = total.count;
  const std::string header = lasHeadFor(heads.front(), total);
  auto file = AtomicFile::create(output);
  if (!file) return tl::unexpected(file.error());
  std::FILE* out = (*file)->stream();
  if (std::fwrite(header.data(), 1, header.size(), out) != header.size())
    return fail(ErrorCode::WriteFailed, "cannot write the merged header", output);
  for (const auto& h : heads)
    if (auto ok = appendRecords(h, out); !ok) return tl::unexpected(ok.error());
  if (auto ok = (*file)->commit(); !ok) return tl::unexpected(ok.error());
  return result;
}

}  // namespace umf::exporter
