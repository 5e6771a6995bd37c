// Handles as index + generation (Box2D's b2WorldId, kept inside the opaque
// pointer type so that no prototype changes): the value a caller holds is a
// token, never an address. A slot's generation rises each time it is freed,
// so a stale token names a live slot with another generation and is refused,
// even when the new object sits at the freed object's address. A slot whose
// generation would wrap is retired, never reused: a stale token is caught
// always, not "until the counter wraps".
#pragma once
#include <cstdint>
#include <mutex>
#include <stdexcept>
#include <vector>

namespace breccia::capi {

template <class T>
class HandleTable {
 public:
  /// Registers `obj` and returns its token (never NULL).
  void* add(T* obj) {
    std::lock_guard<std::mutex> lock(m_);
    std::uint32_t index;
    if (!free_.empty()) {
      index = free_.back();
      free_.pop_back();
    } else {
      if (slots_.size() >= kMaxIndex) throw std::length_error("too many live handles");
      index = static_cast<std::uint32_t>(slots_.size());
      slots_.push_back({nullptr, 1});
    }
    slots_[index].obj = obj;
    return encode(index, slots_[index].generation);
  }

  /// The object behind `token`, or nullptr if it is not live (NULL, freed,
  /// reused by a newer object, or never made here).
  T* find(const void* token) const {
    std::lock_guard<std::mutex> lock(m_);
    const Slot* s = slot(token);
    return s ? s->obj : nullptr;
  }

  /// Unregisters `token` (which must be live): its slot's generation moves on.
  void remove(const void* token) {
    std::lock_guard<std::mutex> lock(m_);
    Slot* s = const_cast<Slot*>(slot(token));
    if (s == nullptr) return;
    s->obj = nullptr;
    if (s->generation == kMaxGeneration) return;  // retired: its tokens stay dead for good
    ++s->generation;
    free_.push_back(static_cast<std::uint32_t>(s - slots_.data()));
  }

 private:
  struct Slot {
    T* obj;
    std::uint32_t generation;  // >= 1, so a token is never NULL
  };
  // A 32-bit pointer holds a 16-bit index and a 16-bit generation.
  static constexpr unsigned kBits = sizeof(std::uintptr_t) * 4;
  static constexpr std::uintptr_t kMask = (std::uintptr_t{1} << kBits) - 1;
  static constexpr std::size_t kMaxIndex = kMask;
  static constexpr std::uint32_t kMaxGeneration = static_cast<std::uint32_t>(kMask);

  static void* encode(std::uint32_t index, std::uint32_t generation) {
    return reinterpret_cast<void*>((static_cast<std::uintptr_t>(generation) << kBits) | index);
  }
  const Slot* slot(const void* token) const {
    const auto v = reinterpret_cast<std::uintptr_t>(token);
    const std::uintptr_t index = v & kMask, generation = v >> kBits;
    if (index >= slots_.size()) return nullptr;
    const Slot& s = slots_[index];
    return s.obj != nullptr && s.generation == generation ? &s : nullptr;
  }

  mutable std::mutex m_;
  std::vector<Slot> slots_;
  std::vector<std::uint32_t> free_;
};

}  // namespace breccia::capi
