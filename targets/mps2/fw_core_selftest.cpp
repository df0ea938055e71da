// core/ on the microcontroller: loads the example blobs (float and its
// fixed-point twin) from flash, runs the actor on probe states, proves that a
// corrupted blob is refused while the loaded model keeps working, and prints
// every output so that scripts/embedded.sh can compare them with the host.
// Two corruptions: a flipped byte (the CRC refuses it) and a changed byte
// behind a recomputed CRC (the load stage refuses it).
#include <array>
#include <cstddef>
#include <span>

#include "blob_fixed.h"
#include "blob_float.h"
#include "core/blob/blob_reader.hpp"
#include "core/blob/load_network.hpp"
#include "core/plants/cartpole/profile.hpp"
#include "probe_states.h"  // kProbes, from tests/data/probe_states.csv
#include "targets/mps2/selftest_corruption.hpp"
#include "targets/mps2/semihosting.hpp"

namespace {

using imbrt::Fixed16;
using imbrt::Role;
using imbrt::Status;


std::span<const std::byte> bytes_of(const unsigned char* data, unsigned int len) {
  return {reinterpret_cast<const std::byte*>(data), len};
}

int failures = 0;
void check(bool ok, const char* what) {
  if (!ok) {
    mps2::write("FAIL: ");
    mps2::write(what);
    mps2::write("\n");
    ++failures;
  }
}

template <class Actor>
bool load_actor(std::span<const std::byte> bytes, Actor& actor, Status& status) {
  imbrt::BlobView view;
  status = imbrt::parse_blob(bytes, view);
  if (status == Status::ok) status = imbrt::load_network(view, Role::actor, actor);
  return status == Status::ok;
}

// Prints "kind,probe,micro-units" so the host compares without float printing here.
void print_output(const char* kind, int probe, float value) {
  mps2::write(kind);
  mps2::write(",");
  mps2::write_int(probe);
  mps2::write(",");
  const float scaled = value * 1e6f;
  mps2::write_int(static_cast<long long>(scaled < 0 ? scaled - 0.5f : scaled + 0.5f));
  mps2::write("\n");
}

imbrt::CartpoleActor<float> actor_float;
imbrt::CartpoleActor<Fixed16> actor_fixed;
std::array<unsigned char, 40960> scratch;  // RAM copy of a blob, to corrupt

}  // namespace

int main() {
  Status status{};
  check(load_actor(bytes_of(blob_float, blob_float_len), actor_float, status), "float blob loads");
  check(load_actor(bytes_of(blob_fixed, blob_fixed_len), actor_fixed, status), "fixed blob loads");

  std::array<float, 1> before{};
  std::array<float, 1> after{};
  for (int p = 0; p < static_cast<int>(kProbes.size()); ++p) {
    std::array<float, 1> a_float{};
    std::array<float, 1> a_fixed{};
    actor_float.forward(kProbes[p], a_float);
    actor_fixed.forward(kProbes[p], a_fixed);
    check(a_float[0] >= -1.0f && a_float[0] <= 1.0f, "float action within [-1, 1]");
    check(a_fixed[0] >= -1.0f && a_fixed[0] <= 1.0f, "fixed action within [-1, 1]");
    print_output("float", p, a_float[0]);
    print_output("fixed", p, a_fixed[0]);
  }

  // A corrupted copy must be refused and leave the running model untouched.
  check(blob_float_len <= scratch.size(), "scratch holds the blob");
  for (unsigned int i = 0; i < blob_float_len && i < scratch.size(); ++i) scratch[i] = blob_float[i];
  scratch[blob_float_len / 2] ^= 0x5A;
  actor_float.forward(kProbes[1], before);
  check(!load_actor(bytes_of(scratch.data(), blob_float_len), actor_float, status), "corrupt blob refused");
  check(status == Status::crc_mismatch, "corruption reported as crc_mismatch");
  actor_float.forward(kProbes[1], after);
  check(before[0] == after[0], "refused load leaves the old model in place");

  // A corrupted byte behind a recomputed CRC: the reader accepts it, so the
  // load stage is what must refuse it (selftest_corruption.hpp).
  for (unsigned int i = 0; i < blob_float_len && i < scratch.size(); ++i) scratch[i] = blob_float[i];
  const std::span<std::byte> copy(reinterpret_cast<std::byte*>(scratch.data()), blob_float_len);
  check(mps2::corrupt_actor_activation_behind_valid_crc(copy), "corruption behind a valid CRC crafted");
  imbrt::BlobView resealed;
  check(imbrt::parse_blob(copy, resealed) == Status::ok, "reader accepts the resealed corruption");
  check(!load_actor(copy, actor_float, status), "corruption behind a valid CRC refused");
  check(status == Status::shape_mismatch, "refused by the load stage (shape_mismatch)");
  actor_float.forward(kProbes[1], after);
  check(before[0] == after[0], "load-stage refusal leaves the old model in place");

  mps2::write(failures == 0 ? "selftest: ok\n" : "selftest: FAILED\n");
  return failures == 0 ? 0 : 1;
}
