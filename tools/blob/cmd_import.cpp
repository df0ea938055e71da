// imb blob import OUT --actor A.onnx [--ve V.onnx] [--fallback F.onnx]
// [--plant P] [--normalisation N.toml]: a float blob from models trained elsewhere. Each model must
// have the plant's compiled shape; the fallback, when not given, is the one
// the trainer computes (the plant's linear feedback). The provenance records
// each model's SHA-256 (prefix; the full hashes are printed). The blob is
// checked by core's reader before OUT is written, whole or not at all.
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "tools/blob/blob_cli.hpp"
#include "tools/blob/blob_codec.hpp"
#include "tools/blob/import_normalisation.hpp"
#include "tools/blob/onnx_network.hpp"
#include "tools/blob/plant_shapes.hpp"
#include "tools/plants/plant_option.hpp"
#include "tools/common/input_file.hpp"
#include "tools/common/provenance.hpp"
#include "tools/common/sha256.hpp"

namespace imb {
namespace {

struct ImportedModel {
  HostNetwork network;
  std::string sha256;
};

ImportedModel import_model(const std::string& path, Role role, const PlantShapes& plant) {
  const std::vector<std::uint8_t> bytes = read_input_bytes(path, input_kind::kOnnx);
  return {onnx_to_network(bytes, path, role, plant.of(role)), sha256_hex(bytes)};
}

// "import actor=3f2a… ve=… fallback=linear commit=…", within the blob's field.
std::string provenance_text(const std::vector<std::pair<std::string, std::string>>& hashes, bool computed_fallback) {
  constexpr std::size_t kHashChars = 16;  // 64 bits: names a file, fits three of them
  std::string s = "imb blob import sha256";
  for (const auto& [what, hash] : hashes) s += " " + what + "=" + hash.substr(0, kHashChars);
  if (computed_fallback) s += " fallback=linear";
  s += std::string(" commit=") + build_commit();
  return s.substr(0, imbrt::blob::metadata::kProvenanceSize);
}

}  // namespace

int run_import(const ImportOptions& opt) {
  const PlantShapes plant = plant_shapes_named(plants::plant_or_default(opt.plant));
  HostBlob blob;
  blob.number_type = NumberType::float32;
  blob.plant_id = std::string(plant.identity.plant_id);
  blob.control_period_us = plant.identity.control_period_us;
  blob.bridge_horizon_steps = static_cast<std::uint16_t>(opt.bridge_horizon_steps);
  blob.action_scale = plant.action_scale;
  std::vector<std::pair<std::string, std::string>> hashes;  // actor, ve, fallback, norm
  std::vector<std::pair<Role, std::string>> files{{Role::actor, opt.actor}, {Role::ve, opt.ve}, {Role::fallback, opt.fallback}};
  for (const auto& [role, path] : files) {
    if (path.empty()) continue;
    ImportedModel m = import_model(path, role, plant);
    std::printf("%s: %s, sha256 %s\n", path.c_str(), imbrt::to_string(role), m.sha256.c_str());
    hashes.emplace_back(imbrt::to_string(role), m.sha256);
    blob.networks.push_back(std::move(m.network));
  }
  if (!opt.normalisation.empty()) {  // before the computed fallback: the file names imported models only
    apply_normalisation_toml(opt.normalisation, blob.networks);
    const std::string hash = sha256_hex(read_input_bytes(opt.normalisation, input_kind::kToml));
    std::printf("%s: normalisation, sha256 %s\n", opt.normalisation.c_str(), hash.c_str());
    hashes.emplace_back(std::string("norm"), hash);
  }
  const bool computed_fallback = opt.fallback.empty();
  if (computed_fallback) {
    if (plant.linear_fallback_gains.empty())
      throw cli::UsageError("plant " + quoted_text(plant.identity.plant_id) +
                            " has no linear fallback the host computes: give --fallback MODEL.onnx");
    blob.networks.push_back(linear_fallback_network(plant.linear_fallback_gains));
  }
  blob.provenance = provenance_text(hashes, computed_fallback);
  const std::vector<std::uint8_t> bytes = encode_blob(blob);
  decode_named_blob(bytes, opt.out);  // core's reader accepts it, or nothing is written
  write_file(opt.out, bytes);
  std::printf("wrote %s: float32 blob for plant '%s' with %zu networks (CRC-32 trailer %08x); provenance: %s\n",
              opt.out.c_str(), blob.plant_id.c_str(), blob.networks.size(), blob_crc_trailer(bytes),
              blob.provenance.c_str());
  return 0;
}

}  // namespace imb
