// Size test only (not product code): ECDSA P-256 verification from Debian's
// BearSSL 0.6 sources (br_ecdsa_i15_vrfy_raw, br_ec_p256_m15, br_sha256),
// linked the way fw_link_loop links libsodium, to compare the two
// verifiers' code and cost (docs/security.md's code budget;
// scripts/bearssl_size_test.sh builds and runs it). Counts SysTick ticks
// under QEMU -icount: SHA-256 of a region the size of the trained float blob
// and the verification of a manifest-sized message's signature made on the
// host; a flipped bit must be refused.
#include <cstddef>
#include <cstdint>

extern "C" {
#include "bearssl_ec.h"
#include "bearssl_hash.h"
}
#include "p256_vector.h"  // kPublicKey (65 B, uncompressed), kSignature (r||s), kMessage
#include "targets/mps2/semihosting.hpp"
#include "targets/mps2/systick.hpp"

namespace {

void sha256(const void* data, std::size_t size, unsigned char out[32]) {
  br_sha256_context c;
  br_sha256_init(&c);
  br_sha256_update(&c, data, size);
  br_sha256_out(&c, out);
}

bool verify(const unsigned char* message, std::size_t size, const unsigned char* signature) {
  unsigned char hash[32];
  sha256(message, size, hash);
  br_ec_public_key key{BR_EC_secp256r1, const_cast<unsigned char*>(kPublicKey), sizeof kPublicKey};
  return br_ecdsa_i15_vrfy_raw(&br_ec_p256_m15, hash, sizeof hash, &key, signature, 64) == 1;
}

constexpr std::size_t kBlobBytes = 37868;  // the trained float blob (bench/results/deploy.md)
// Hashed for its cost only: flash from 0x400 on (the content does not change SHA-256's work).
const unsigned char* const kRegion = reinterpret_cast<const unsigned char*>(0x400);

}  // namespace

int main() {
  mps2::report_ticks("baseline", mps2::ticks_for([] {}));
  unsigned char hash[32];
  mps2::report_ticks("sha256_blob", mps2::ticks_for([&] { sha256(kRegion, kBlobBytes, hash); }));
  bool good = false;
  mps2::report_ticks("ecdsa_p256_verify_manifest", mps2::ticks_for([&] { good = verify(kMessage, sizeof kMessage, kSignature); }));
  unsigned char forged[64];
  for (int i = 0; i < 64; ++i) forged[i] = kSignature[i];
  forged[10] ^= 1;
  const bool refused = !verify(kMessage, sizeof kMessage, forged);
  mps2::write(good && refused ? "verify,ok\n" : "verify,FAILED\n");
  mps2::exit(good && refused ? 0 : 1);
}
