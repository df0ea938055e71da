// Fixed16 bit for bit on the microcontroller: the firmware plant's golden
// blob (its actor and VE, imbrt::firmware::Plant's compiled shapes) on the
// golden inputs (targets/mps2/golden_inputs.hpp) must give exactly the
// outputs committed in the plant's golden CSV (tests/data/golden_fixed16.cmake
// names both), which the host and aarch64 check too
// (tests/embedded/test_golden_vectors.cpp).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "blob_golden_fixed.h"
#include "core/blob/blob_reader.hpp"
#include "core/blob/load_network.hpp"
#include "firmware_plant.hpp"
#include "golden_fixed16.h"  // kGoldenActor, kGoldenVe, from the plant's golden CSV
#include "targets/mps2/golden_inputs.hpp"
#include "targets/mps2/semihosting.hpp"

namespace {

using Plant = imbrt::firmware::Plant;

// Copied into RAM and read in place: both must give the golden bits.
Plant::Actor<imbrt::Fixed16> actor;
Plant::Ve<imbrt::Fixed16> ve;
Plant::Actor<imbrt::Fixed16, imbrt::DenseViewT> actor_in_place;
Plant::Ve<imbrt::Fixed16, imbrt::DenseViewT> ve_in_place;

template <class Net, std::size_t N>
int mismatches(const Net& net, const std::array<std::array<std::int32_t, Net::kOut>, N>& golden, const char* name) {
  int bad = 0;
  for (int v = 0; v < static_cast<int>(N); ++v) {
    std::array<std::int32_t, Net::kOut> y{};
    net.forward_q16(imbrt::golden::inputs<Net::kIn>(v), y);
    if (y != golden[v]) {
      mps2::write("golden: mismatch ");
      mps2::write(name);
      mps2::write(" vector ");
      mps2::write_int(v);
      mps2::write("\n");
      ++bad;
    }
  }
  return bad;
}

}  // namespace

int main() {
  imbrt::BlobView view;
  const std::span<const std::byte> bytes{reinterpret_cast<const std::byte*>(blob_golden_fixed), blob_golden_fixed_len};
  if (imbrt::parse_blob(bytes, view) != imbrt::Status::ok ||
      imbrt::load_networks(view, imbrt::LoadTarget{imbrt::Role::actor, actor},
                           imbrt::LoadTarget{imbrt::Role::ve, ve}) != imbrt::Status::ok ||
      imbrt::load_networks(view, imbrt::LoadTarget{imbrt::Role::actor, actor_in_place},
                           imbrt::LoadTarget{imbrt::Role::ve, ve_in_place}) != imbrt::Status::ok) {
    mps2::write("golden: blob failed to load\n");
    return 1;
  }
  static_assert(kGoldenActor.size() == imbrt::golden::kVectors && kGoldenVe.size() == imbrt::golden::kVectors);
  const int bad = mismatches(actor, kGoldenActor, "actor") + mismatches(ve, kGoldenVe, "ve") +
                  mismatches(actor_in_place, kGoldenActor, "actor in place") +
                  mismatches(ve_in_place, kGoldenVe, "ve in place");
  mps2::write("golden: ");
  mps2::write(Plant::kPlantId);
  mps2::write(bad == 0 ? ": ok (" : ": FAILED (");
  mps2::write_int(2 * imbrt::golden::kVectors);
  mps2::write(" vectors bit for bit, copied and in place)\n");
  return bad == 0 ? 0 : 1;
}
