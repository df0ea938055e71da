#pragma once
// Three blob slots in one memory region (hal::BlobStorage): on the mps2
// boards a linker-script region of the boards' PSRAM (mps2.ld, SLOTS), in
// host tests a plain buffer. Each slot is a 32-byte header and the blob
// after it. Three, so a deploy always has a slot to stage into that is
// neither the running one nor the rollback target (DeployReceiver): a
// refused or interrupted deploy leaves both as they were.
// The header is written last and its own CRC covers it, so a slot torn at
// any byte (power loss mid-transfer or mid-header) reads as blank, never as
// a blob; the blob itself is fully validated again before it runs
// (select_boot_slot).
// Header (little-endian u32s): magic "IMBS", generation, length, blob CRC-32,
// state (1 committed, 2 revoked by a rollback), the image's security version,
// the security floor at its commit, header CRC-32 of the 28 bytes before.
// The device's stored minimum security version (anti-rollback) is the
// highest version or floor of any intact header (security_floor()): it lives
// in the same headers the commit writes, so it survives power loss exactly
// as the slots do.
// Every change to the region goes through the Flash policy (erase, write):
// RamFlash on the device; host tests count the operations and cut the
// power after any of them (tests/hil/test_slot_power_cut.cpp).
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/base/byte_io.hpp"
#include "core/base/crc32.hpp"
#include "hal/blob_storage.hpp"

namespace imbrt::deploy {

enum class SlotState : std::uint32_t { blank = 0, committed = 1, revoked = 2 };

struct SlotHeader {
  static constexpr std::uint32_t kMagic = 0x53424D49u;  // "IMBS"
  static constexpr std::size_t kBytes = 32;             // all used, the blob starts 8-aligned
  // The last generation a commit may take: past it the device refuses to
  // deploy (NACK generation_exhausted) rather than wrap to an older number.
  static constexpr std::uint32_t kMaxGeneration = 0xFFFFFFFFu;
  std::uint32_t generation = 0;
  std::uint32_t length = 0;
  std::uint32_t blob_crc = 0;
  SlotState state = SlotState::blank;
  std::uint32_t security_version = 0;  // the image's (0: unsigned)
  std::uint32_t security_floor = 0;    // the device's minimum when this header was written
};

// Byte-writable storage (the mps2 PSRAM, a host buffer): a write lands as given.
struct RamFlash {
  void erase(std::span<std::byte> range) {
    for (std::byte& b : range) b = std::byte{0};
  }
  void write(std::span<std::byte> to, std::span<const std::byte> from) {
    for (std::size_t i = 0; i < from.size(); ++i) to[i] = from[i];
  }
};

template <class Flash>
class BlobSlotsT {
 public:
  static constexpr int kSlots = 3;

  // `region` is split in three equal slots; it outlives this object.
  explicit BlobSlotsT(std::span<std::byte> region, Flash flash = Flash{}) : region_(region), flash_(flash) {}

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
    const std::span<const std::byte> h = header_bytes(i);
    if (le::u32(h, 0) != SlotHeader::kMagic || le::u32(h, 28) != crc32(h.first(28))) return false;
    out.generation = le::u32(h, 4);
    out.length = le::u32(h, 8);
    out.blob_crc = le::u32(h, 12);
    out.state = static_cast<SlotState>(le::u32(h, 16));
    out.security_version = le::u32(h, 20);
    out.security_floor = le::u32(h, 24);
    return out.length != 0 && out.length <= capacity();
  }

  // The newest generation of any intact header but slot `except`'s (0: none).
  // Revoked headers count too, so a new commit is newer than every blob the
  // device ever held that is still on it.
  std::uint32_t newest_generation(int except = -1) const {
    std::uint32_t g = 0;
    SlotHeader h;
    for (int i = 0; i < kSlots; ++i)
      if (i != except && header(i, h) && h.generation > g) g = h.generation;
    return g;
  }

  // The stored minimum security version: the highest version or floor of
  // any intact header, revoked ones included; `holder` gets a slot holding it (-1: none).
  std::uint32_t security_floor(int* holder = nullptr) const {
    std::uint32_t f = 0;
    if (holder != nullptr) *holder = -1;
    SlotHeader h;
    for (int i = 0; i < kSlots; ++i) {
      if (!header(i, h)) continue;
      const std::uint32_t held = h.security_version > h.security_floor ? h.security_version : h.security_floor;
      if (held > f) {
        f = held;
        if (holder != nullptr) *holder = i;
      }
    }
    return f;
  }

  // Starts a rewrite of slot i: its header first, so a torn write is blank.
  void erase(int i) { flash_.erase(header_bytes(i)); }
  // Fills the blob area of slot i (between erase() and write_header()).
  void write_data(int i, std::size_t offset, std::span<const std::byte> bytes) {
    flash_.write(data_bytes(i).subspan(offset, bytes.size()), bytes);
  }
  std::span<const std::byte> data(int i) const { return data_bytes(i); }
  // One write of the whole header: torn anywhere, its CRC fails and the slot reads as blank.
  void write_header(int i, const SlotHeader& h) {
    std::byte out[SlotHeader::kBytes] = {};
    const std::span<std::byte> o(out);
    le::put_u32(o, 0, SlotHeader::kMagic);
    le::put_u32(o, 4, h.generation);
    le::put_u32(o, 8, h.length);
    le::put_u32(o, 12, h.blob_crc);
    le::put_u32(o, 16, static_cast<std::uint32_t>(h.state));
    le::put_u32(o, 20, h.security_version);
    le::put_u32(o, 24, h.security_floor);
    le::put_u32(o, 28, crc32(std::span<const std::byte>(o.first(28))));
    flash_.write(header_bytes(i), o);
  }

 private:
  std::size_t slot_bytes() const { return (region_.size() / kSlots) & ~std::size_t{7}; }
  std::span<std::byte> header_bytes(int i) const {
    return region_.subspan(static_cast<std::size_t>(i) * slot_bytes(), SlotHeader::kBytes);
  }
  std::span<std::byte> data_bytes(int i) const {
    return region_.subspan(static_cast<std::size_t>(i) * slot_bytes() + SlotHeader::kBytes, capacity());
  }
  std::span<std::byte> region_;
  Flash flash_;
};

using BlobSlots = BlobSlotsT<RamFlash>;
static_assert(hal::BlobStorage<BlobSlots>);

// The slot to run at boot: the committed slot of the highest generation
// whose blob `check` accepts (check(bytes) == true: fully validated), the
// lowest index on a tie (only a crafted region has one), or -1 (the built-in
// blob). Slot `except` is left out: with the running slot, that is the
// rollback target.
template <class Slots, class Check>
int select_boot_slot(const Slots& slots, Check check, int except = -1) {
  int best = -1;
  std::uint32_t best_generation = 0;
  for (int i = 0; i < slots.slot_count(); ++i) {
    SlotHeader h;
    if (i == except) continue;
    const std::span<const std::byte> b = slots.slot(i);
    if (b.empty() || !slots.header(i, h) || (best >= 0 && h.generation <= best_generation)) continue;
    if (!check(b)) continue;
    best = i;
    best_generation = h.generation;
  }
  return best;
}

}  // namespace imbrt::deploy
