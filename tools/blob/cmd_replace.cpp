// imb blob replace BASE --network ve --from DONOR OUT: BASE with one network
// taken from DONOR (e.g. a new actor with an older, better-bridging VE), to
// measure which network a behaviour comes from. Both blobs are validated; the
// two networks must have the same shape (the runtime's networks are compiled
// types); OUT is written whole or not at all.
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "tools/blob/blob_cli.hpp"
#include "tools/blob/blob_codec.hpp"
#include "tools/blob/plant_check.hpp"

namespace imb {
namespace {

HostNetwork& network_of(HostBlob& blob, Role role, const std::string& path) {
  for (HostNetwork& n : blob.networks)
    if (n.role == role) return n;
  throw std::runtime_error(path + ": has no " + std::string(imbrt::to_string(role)) + " network");
}

void require_same_shape(const HostNetwork& a, const HostNetwork& b, const std::string& donor) {
  const std::string role = imbrt::to_string(a.role);
  if (a.residual != b.residual || a.layers.size() != b.layers.size())
    throw std::runtime_error(donor + ": its " + role + " network has another structure (layers, residual)");
  for (std::size_t k = 0; k < a.layers.size(); ++k) {
    const HostLayer &x = a.layers[k], &y = b.layers[k];
    if (x.in != y.in || x.out != y.out || x.activation != y.activation)
      throw std::runtime_error(donor + ": " + role + " layer " + std::to_string(k) + " is " + std::to_string(y.in) +
                               " -> " + std::to_string(y.out) + " " + imbrt::to_string(y.activation) +
                               ", the base's " + std::to_string(x.in) + " -> " + std::to_string(x.out) + " " +
                               imbrt::to_string(x.activation));
  }
}

}  // namespace

int run_replace(const ReplaceOptions& opt) {
  const Role role = network_role(opt.network, "--network");
  check_requested_plant(opt.plant);
  const auto base_bytes = read_file(opt.base);
  const auto donor_bytes = read_file(opt.donor);
  HostBlob out = decode_named_blob(base_bytes, opt.base);
  HostBlob donor = decode_named_blob(donor_bytes, opt.donor);
  // The donor must be for the base's plant (or both for --plant's).
  require_plant(donor, opt.donor, blob_plant(out, opt.base, opt.plant));
  const std::uint32_t donor_crc = blob_crc_trailer(donor_bytes);
  if (donor.number_type != out.number_type || donor.plant_id != out.plant_id)
    throw std::runtime_error(opt.donor + ": another number type or plant than " + opt.base);
  HostNetwork& target = network_of(out, role, opt.base);
  const HostNetwork& source = network_of(donor, role, opt.donor);
  require_same_shape(target, source, opt.donor);
  target = source;
  if (role == Role::ve) out.ve_bound = donor.ve_bound;  // the bound describes that VE
  char suffix[48];
  std::snprintf(suffix, sizeof suffix, " +%s of %08x", imbrt::to_string(role), donor_crc);
  if (out.provenance.size() + std::strlen(suffix) > imbrt::blob::metadata::kProvenanceSize)
    throw std::runtime_error(opt.base + ": its provenance leaves no room to record the replacement ('" + suffix + "')");
  out.provenance += suffix;
  const std::vector<std::uint8_t> bytes = encode_blob(out, blob_version(base_bytes));
  write_file(opt.out, bytes);
  std::printf("wrote %s: %s with the %s network of %s (CRC-32 trailer %08x); provenance: %s\n", opt.out.c_str(),
              opt.base.c_str(), imbrt::to_string(role), opt.donor.c_str(), donor_crc,
              out.provenance.c_str());
  return 0;
}

}  // namespace imb
