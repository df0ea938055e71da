#pragma once
// Blobs for deploy tests: read a file, and variants of a blob made through
// the host codec (a moved actor bias, another plant, a wrong shape).
#include <gtest/gtest.h>

#include <cstddef>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <sodium.h>

#include "core/base/byte_io.hpp"
#include "tools/blob/blob_codec.hpp"
#include "tools/sign/host_image.hpp"

namespace deploy_test {

using Bytes = std::vector<std::byte>;

inline Bytes read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<char> c((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Bytes b(c.size());
  std::memcpy(b.data(), c.data(), c.size());
  return b;
}

inline Bytes encode(const imb::HostBlob& h, std::uint16_t version = imbrt::blob::kFormatVersion) {
  const std::vector<std::uint8_t> v = imb::encode_blob(h, version);
  Bytes b(v.size());
  std::memcpy(b.data(), v.data(), v.size());
  return b;
}

inline imb::HostBlob decode(const Bytes& b) {
  imb::HostBlob h;
  EXPECT_EQ(imb::decode_blob(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(b.data()), b.size()), h),
            imbrt::Status::ok);
  return h;
}

inline imb::HostNetwork& network(imb::HostBlob& h, imb::Role r) {
  for (auto& n : h.networks)
    if (n.role == r) return n;
  ADD_FAILURE() << "no network";
  return h.networks.front();
}

// The same blob in format v1: valid, but not readable in place.
inline Bytes as_v1(const Bytes& blob) { return encode(decode(blob), 1); }

// A blob's identity as the device reports it: its CRC-32 trailer.
inline std::uint32_t blob_id(const Bytes& b) { return imbrt::le::u32(std::span<const std::byte>(b), b.size() - 4); }

// The blob with its actor's output bias moved (so its commands differ), float or fixed point.
inline Bytes with_actor_bias_moved(const Bytes& blob, float delta) {
  imb::HostBlob h = decode(blob);
  imb::HostLayer& last = network(h, imb::Role::actor).layers.back();
  last.bias[0] += delta;
  if (!last.bias_q.empty()) last.bias_q[0] += static_cast<std::int32_t>(delta * static_cast<float>(1 << last.output_frac_bits));
  return encode(h);
}

inline Bytes with_plant(const Bytes& blob, const std::string& plant) {
  imb::HostBlob h = decode(blob);
  h.plant_id = plant;
  return encode(h);
}

// 4 → 64 → 1: a valid blob, not the compiled actor.
inline Bytes with_actor_layer_dropped(const Bytes& blob) {
  imb::HostBlob h = decode(blob);
  auto& layers = network(h, imb::Role::actor).layers;
  layers.erase(layers.begin() + 1);
  return encode(h);
}

// A key pair made for one test process (libsodium's random source): never stored.
struct TestKey {
  imb::sign::SecretKey secret;
  imbrt::signature::PublicKey pub{};
  TestKey() {
    EXPECT_EQ(sodium_init() < 0, false);
    crypto_sign_keypair(pub.data(), secret.bytes.data());
  }
};

// `blob` signed with `key` at `security_version` (imb blob sign's code).
inline Bytes signed_image(const Bytes& blob, const TestKey& key, std::uint32_t security_version) {
  const std::vector<std::uint8_t> v = imb::sign::sign_blob(
      std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(blob.data()), blob.size()), key.secret,
      security_version);
  Bytes b(v.size());
  std::memcpy(b.data(), v.data(), v.size());
  return b;
}

}  // namespace deploy_test
