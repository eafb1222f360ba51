#pragma once
// A flat hash index from names to their positions in a list (a net's node names), for nets of
// 100,000 nodes: one array of 8-byte slots instead of a tree or a node-based hash map, so that
// building it allocates once and a lookup touches one slot and, on a hash match, the name. Not
// for use outside analysis/.

#include <cstdint>
#include <functional>
#include <string_view>
#include <utility>
#include <vector>

namespace lr::internal {

/// `NameOf(int position) -> std::string_view` gives the name at a position; the names must not
/// change while the index is used.
template <typename NameOf>
class NameIndex {
 public:
  static constexpr int kAbsent = -1;

  /// Room for `count` names without growing.
  NameIndex(std::size_t count, NameOf name_of) : name_of_(std::move(name_of)) {
    Rehash(CapacityFor(count));
  }

  /// Maps the name at `position` (at least 0) to it unless the name is mapped already. Returns
  /// the position the name maps to (the earlier one when it was there) and whether it was
  /// inserted.
  std::pair<int, bool> TryEmplace(int position) {
    if (2 * (size_ + 1) > slots_.size()) Rehash(slots_.size() * 2);
    const std::string_view name = name_of_(position);
    const std::uint32_t hash = Hash(name);
    for (std::size_t i = hash & mask_;; i = (i + 1) & mask_) {
      Slot& slot = slots_[i];
      if (slot.position == kAbsent) {
        slot = Slot{hash, position};
        ++size_;
        return {position, true};
      }
      if (slot.hash == hash && name_of_(slot.position) == name) return {slot.position, false};
    }
  }

  /// The position `name` maps to, or kAbsent.
  int Find(std::string_view name) const {
    const std::uint32_t hash = Hash(name);
    for (std::size_t i = hash & mask_;; i = (i + 1) & mask_) {
      const Slot& slot = slots_[i];
      if (slot.position == kAbsent) return kAbsent;
      if (slot.hash == hash && name_of_(slot.position) == name) return slot.position;
    }
  }

  std::size_t size() const { return size_; }

 private:
  struct Slot {
    std::uint32_t hash = 0;
    int position = kAbsent;
  };

  static std::uint32_t Hash(std::string_view name) {
    return static_cast<std::uint32_t>(std::hash<std::string_view>{}(name));
  }
  // A power of two at least twice `count` (load factor at most 1/2, so probes stay short).
  static std::size_t CapacityFor(std::size_t count) {
    std::size_t capacity = 16;
    while (capacity < 2 * count) capacity *= 2;
    return capacity;
  }
  void Rehash(std::size_t capacity) {
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(capacity, Slot{});
    mask_ = capacity - 1;
    for (const Slot& slot : old) {
      if (slot.position == kAbsent) continue;
      std::size_t i = slot.hash & mask_;
      while (slots_[i].position != kAbsent) i = (i + 1) & mask_;
      slots_[i] = slot;
    }
  }

  NameOf name_of_;
  std::vector<Slot> slots_;
  std::size_t mask_ = 0;
  std::size_t size_ = 0;
};

}  // namespace lr::internal
