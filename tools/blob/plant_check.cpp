#include "tools/blob/plant_check.hpp"

#include <cstring>
#include <stdexcept>

#include "core/blob/blob_reader.hpp"
#include "tools/common/cli_error.hpp"
#include "tools/blob/plant_shapes.hpp"
#include "tools/plants/lqr_fallback.hpp"
#include "tools/plants/plant_dispatch.hpp"

namespace imb {

PlantIdentity plant_identity(std::string_view plant_id) {
  return plants::visit_plant(plant_id, []<class Plant>() { return identity_of<typename Plant::Profile>(); });
}

PlantIdentity host_plant() { return plant_identity(plants::default_plant_id()); }

PlantShapes plant_shapes_named(std::string_view name) {
  try {
    return plants::visit_plant(name, []<class P>() {
      PlantShapes s = plant_shapes_of<typename P::Profile>();
      // The trainer's default fallback (tools/plants/lqr_fallback.hpp), a = w · s.
      for (double w : plants::default_lqr_fallback_weights<P>()) s.linear_fallback_gains.push_back(static_cast<float>(w));
      return s;
    });
  } catch (const plants::UnknownPlant& e) {
    throw cli::UsageError(e.what());
  }
}

void require_plant(std::string_view blob_plant_id, std::uint32_t blob_period_us, const std::string& file,
                   const PlantIdentity& expected) {
  const std::string runs(expected.plant_id);
  if (blob_plant_id != expected.plant_id)
    throw std::runtime_error(file + ": blob is for plant '" + std::string(blob_plant_id) + "', this command runs '" +
                             runs + "'");
  if (blob_period_us != 0 && blob_period_us != expected.control_period_us)
    throw std::runtime_error(file + ": blob's control period is " + std::to_string(blob_period_us) + " us, plant '" +
                             runs + "' runs at " + std::to_string(expected.control_period_us) + " us");
}

void require_plant(const imbrt::BlobMetadata& m, const std::string& file, const PlantIdentity& expected) {
  // NUL-padded, may fill the field (the reader checked the text).
  const std::string_view id(m.plant_id.data(), strnlen(m.plant_id.data(), m.plant_id.size()));
  require_plant(id, m.control_period_us, file, expected);
}

void require_plant(const HostBlob& blob, const std::string& file, const PlantIdentity& expected) {
  require_plant(blob.plant_id, blob.control_period_us, file, expected);
}

void require_plant(std::span<const std::uint8_t> bytes, const std::string& file, const PlantIdentity& expected) {
  imbrt::BlobSummary summary;
  if (imbrt::validate_blob(std::as_bytes(bytes), summary) != imbrt::Status::ok) return;
  require_plant(summary.metadata, file, expected);
}

}  // namespace imb
