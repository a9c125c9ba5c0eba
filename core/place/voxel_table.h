#pragma once
// A hash table from voxel keys to values, open addressing with linear probing: the descriptor
// and ICP passes look up a voxel for every point of a dense submap, where a node-based
// std::unordered_map spends most of its time allocating nodes and chasing pointers. Values
// are kept in insertion order, so a walk over the table is deterministic.
#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "place/voxel_grid.h"

namespace umf::place {

template <class Value>
class VoxelTable {
 public:
  /// The value of `key`, default-constructed on first use.
  Value& operator[](VoxelKey key) {
    if (2 * (values_.size() + 1) > slots_.size()) grow(values_.size() + 1);
    size_t slot = probe(key);
    if (slots_[slot] == kEmpty) {
      slots_[slot] = key, index_[slot] = uint32_t(values_.size());
      keys_.push_back(key), values_.emplace_back();
    }
    return values_[index_[slot]];
  }

  /// Calls `fn(value_of(keys[i]), i)` for each i in order, a value default-constructed on
  /// first use: the same as operator[] in a loop, but the slots of later keys are fetched
  /// while earlier ones are combined. A lookup in a table larger than the cache (a submap's
  /// voxels, several megabytes) waits on memory otherwise. Keys may repeat.
  template <class Fn>
  void updateEach(const std::vector<VoxelKey>& keys, Fn&& fn) {
    const size_t n = keys.size();
    for (size_t i = 0; i < n; ++i) {
      if (2 * (values_.size() + 1) > slots_.size()) grow(values_.size() + 1);
      prefetchAhead(keys, i);
      const size_t slot = probe(keys[i]);
      if (slots_[slot] == kEmpty) {
        slots_[slot] = keys[i], index_[slot] = uint32_t(values_.size());
        keys_.push_back(keys[i]), values_.emplace_back();
      }
      fn(values_[index_[slot]], i);
    }
  }

  /// Calls `fn(value_of(keys[i]) or nullptr, i)` for each i in order, fetching ahead as
  /// updateEach does.
  template <class Fn>
  void findEach(const std::vector<VoxelKey>& keys, Fn&& fn) const {
    for (size_t i = 0; i < keys.size(); ++i) {
      if (slots_.empty()) {
        fn(static_cast<const Value*>(nullptr), i);
        continue;
      }
      prefetchAhead(keys, i);
      const size_t slot = probe(keys[i]);
      fn(slots_[slot] == kEmpty ? nullptr : &values_[index_[slot]], i);
    }
  }

  const Value* find(VoxelKey key) const {
    if (slots_.empty()) return nullptr;
    const size_t slot = probe(key);
    return slots_[slot] == kEmpty ? nullptr : &values_[index_[slot]];
  }

  /// Empties the table and keeps its slots.
  void clear() {
    std::fill(slots_.begin(), slots_.end(), kEmpty);
    keys_.clear(), values_.clear();
  }

  size_t size() const { return values_.size(); }
  /// Keys and values in insertion order.
  const std::vector<VoxelKey>& keys() const { return keys_; }
  const std::vector<Value>& values() const { return values_; }
  std::vector<Value>& values() { return values_; }

 private:
  // No key has its top bit set (three 21-bit fields), so it marks an empty slot.
  static constexpr VoxelKey kEmpty = ~VoxelKey(0);

  // splitmix64's finaliser: neighbouring voxels differ in a few low bits of each field.
  static uint64_t mix(uint64_t x) {
    x ^= x >> 30;
    x *= 0xbf58476d1ce4e5b9ULL;
    x ^= x >> 27;
    x *= 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
  }

  // The slot of keys[i + 16] and the value of keys[i + 8] (whose slot is cached by now)
  // towards the cache. Only a hint: a later insertion may still move things.
  void prefetchAhead(const std::vector<VoxelKey>& keys, size_t i) const {
    constexpr size_t kSlotsAhead = 16, kValuesAhead = 8;
    const size_t mask = slots_.size() - 1;
    if (i + kSlotsAhead < keys.size()) {
      const size_t slot = mix(keys[i + kSlotsAhead]) & mask;
      __builtin_prefetch(&slots_[slot]);
      __builtin_prefetch(&index_[slot]);
    }
    if (i + kValuesAhead < keys.size()) {
      const size_t slot = probe(keys[i + kValuesAhead]);
      if (slots_[slot] != kEmpty) __builtin_prefetch(&values_[index_[slot]]);
    }
  }

  size_t probe(VoxelKey key) const {
    const size_t mask = slots_.size() - 1;
    size_t slot = mix(key) & mask;
    while (slots_[slot] != kEmpty && slots_[slot] != key) slot = (slot + 1) & mask;
    return slot;
  }

  // At least twice `count` slots (a power of two, at least double the current), filled again.
  void grow(size_t count) {
    size_t size = std::max<size_t>(256, 2 * slots_.size());
    while (size < 2 * count) size *= 2;
    slots_.assign(size, kEmpty);
    index_.assign(slots_.size(), 0);
    for (uint32_t i = 0; i < keys_.size(); ++i) {
      const size_t slot = probe(keys_[i]);
      slots_[slot] = keys_[i], index_[slot] = i;
    }
  }

  std::vector<VoxelKey> slots_;  // slot -> key, kEmpty when free
  std::vector<uint32_t> index_;  // slot -> index into keys_ / values_
  std::vector<VoxelKey> keys_;
  std::vector<Value> values_;
};

}  // namespace umf::place
