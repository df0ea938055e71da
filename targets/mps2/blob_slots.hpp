#pragma once
// Two blob slots in one memory region (hal::BlobStorage): on the mps2 boards
// a linker-script region of the RAM-like "flash" at 0x0 (mps2.ld,
// `.blob_slots`), in host tests a plain buffer. Each slot is a 32-byte
// header and the blob after it. The header is written last, and its own CRC
// covers it, so a slot torn at any byte (power loss mid-transfer or
// mid-header) reads as blank, never as a blob; the blob itself is fully
// validated again before it runs (select_boot_slot).
// Header (little-endian u32s): magic "IMBS", generation, length, blob CRC-32,
// state (1 committed, 2 revoked by a rollback), header CRC-32 of the 20 bytes before.
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/base/byte_io.hpp"
#include "core/base/crc32.hpp"
#include "core/base/byte_io.hpp"
#include "hal/blob_storage.hpp"

namespace imbrt::deploy {

enum class SlotState : std::uint32_t { blank = 0, committed = 1, revoked = 2 };

struct SlotHeader {
  static constexpr std::uint32_t kMagic = 0x53424D49u;  // "IMBS"
  static constexpr std::size_t kBytes = 32;             // 24 used, the blob starts 8-aligned
  std::uint32_t generation = 0;
  std::uint32_t length = 0;
  std::uint32_t blob_crc = 0;
  SlotState state = SlotState::blank;
};

class BlobSlots {
 public:
  static constexpr int kSlots = 2;

  // `region` is split in two equal slots; it outlives this object.
  explicit BlobSlots(std::span<std::byte> region) : region_(region) {}

  int slot_count() const { return kSlots; }
  std::size_t capacity() const { return slot_bytes() > SlotHeader::kBytes ? slot_bytes() - SlotHeader::kBytes : 0; }

  // A committed slot's blob (its CRC checked here); empty if blank, revoked or torn.
  std::span<const std::byte> slot(int i) const {
    SlotHeader h;
    if (!header(i, h) || h.state != SlotState::committed) return {};
    const std::span<const std::byte> b = data(i).first(h.length);
    return crc32(b) == h.blob_crc ? b : std::span<const std::byte>{};
  }

  // The header if it is intact (magic, own CRC, length within the slot).
  bool header(int i, SlotHeader& out) const {
    if (i < 0 || i >= kSlots || capacity() == 0) return false;
    const std::span<const std::byte> h = region_.subspan(static_cast<std::size_t>(i) * slot_bytes(), SlotHeader::kBytes);
    if (le::u32(h, 0) != SlotHeader::kMagic || le::u32(h, 20) != crc32(h.first(20))) return false;
    out.generation = le::u32(h, 4);
    out.length = le::u32(h, 8);
    out.blob_crc = le::u32(h, 12);
    out.state = static_cast<SlotState>(le::u32(h, 16));
    return out.length != 0 && out.length <= capacity();
  }

  // The newest generation of any intact header (0: none).
  std::uint32_t newest_generation() const {
    std::uint32_t g = 0;
    SlotHeader h;
    for (int i = 0; i < kSlots; ++i)
      if (header(i, h) && h.generation > g) g = h.generation;
    return g;
  }

  // Starts a rewrite of slot i: its header first, so a torn write is blank.
  void erase(int i) {
    for (std::byte& b : region_.subspan(static_cast<std::size_t>(i) * slot_bytes(), SlotHeader::kBytes)) b = std::byte{0};
  }
  // The slot's blob area, written by the deploy receiver between erase() and commit().
  std::span<std::byte> data(int i) {
    return region_.subspan(static_cast<std::size_t>(i) * slot_bytes() + SlotHeader::kBytes, capacity());
  }
  std::span<const std::byte> data(int i) const {
    return region_.subspan(static_cast<std::size_t>(i) * slot_bytes() + SlotHeader::kBytes, capacity());
  }
  void write_header(int i, const SlotHeader& h) {
    const std::span<std::byte> out = region_.subspan(static_cast<std::size_t>(i) * slot_bytes(), SlotHeader::kBytes);
    le::put_u32(out, 0, SlotHeader::kMagic);
    le::put_u32(out, 4, h.generation);
    le::put_u32(out, 8, h.length);
    le::put_u32(out, 12, h.blob_crc);
    le::put_u32(out, 16, static_cast<std::uint32_t>(h.state));
    le::put_u32(out, 20, crc32(std::span<const std::byte>(out.first(20))));
  }

 private:
  std::size_t slot_bytes() const { return (region_.size() / kSlots) & ~std::size_t{7}; }
  std::span<std::byte> region_;
};

static_assert(hal::BlobStorage<BlobSlots>);

// The slot to run at boot: the newest committed slot whose blob `check`
// accepts (check(bytes) == true: fully validated), or -1 (the built-in blob).
template <class Check>
int select_boot_slot(const BlobSlots& slots, Check check) {
  int best = -1;
  std::uint32_t best_generation = 0;
  for (int i = 0; i < slots.slot_count(); ++i) {
    SlotHeader h;
    const std::span<const std::byte> b = slots.slot(i);
    if (b.empty() || !slots.header(i, h) || (best >= 0 && h.generation <= best_generation)) continue;
    if (!check(b)) continue;
    best = i;
    best_generation = h.generation;
  }
  return best;
}

}  // namespace imbrt::deploy
