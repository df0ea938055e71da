#include "tools/blob/plant_check.hpp"

#include <cstring>
#include <stdexcept>

#include "core/blob/blob_reader.hpp"
#include "tools/plants/plant_dispatch.hpp"

namespace imb {

PlantIdentity plant_identity(std::string_view plant_id) {
  return plants::visit_plant(plant_id, []<class Plant>() { return identity_of<typename Plant::Profile>(); });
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

PlantIdentity input_plant(std::string_view kind, std::string_view input_plant_id, std::uint32_t period_us,
                          const std::string& file, const std::string& requested) {
  const std::string what = file + ": " + std::string(kind) + " is for plant " + quoted_text(std::string(input_plant_id));
  if (requested.empty() && !plants::is_plant(input_plant_id))
    throw std::runtime_error(what + ", which is not registered (known plants: " + plants::plant_id_list() + ")");
  const PlantIdentity expected =
      plant_identity(requested.empty() ? input_plant_id : std::string_view(plants::known_plant(requested, "--plant")));
  if (input_plant_id != expected.plant_id)
    throw std::runtime_error(what + ", this command runs '" + std::string(expected.plant_id) + "'");
  require_plant(input_plant_id, period_us, file, expected);  // the control period
  return expected;
}

PlantIdentity blob_plant(std::string_view blob_plant_id, std::uint32_t blob_period_us, const std::string& file,
                         const std::string& requested) {
  return input_plant("blob", blob_plant_id, blob_period_us, file, requested);
}

void check_requested_plant(const std::string& requested) {
  if (!requested.empty()) plants::known_plant(requested, "--plant");
}

PlantIdentity blob_plant(const HostBlob& blob, const std::string& file, const std::string& requested) {
  return blob_plant(blob.plant_id, blob.control_period_us, file, requested);
}

PlantIdentity blob_plant(std::span<const std::uint8_t> bytes, const std::string& file, const std::string& requested) {
  imbrt::BlobSummary summary;
  if (imbrt::validate_blob(std::as_bytes(bytes), summary) != imbrt::Status::ok)
    return plant_identity(requested.empty() ? plants::default_plant_id() : plants::known_plant(requested, "--plant"));
  const imbrt::BlobMetadata& m = summary.metadata;
  const std::string_view id(m.plant_id.data(), strnlen(m.plant_id.data(), m.plant_id.size()));
  return blob_plant(id, m.control_period_us, file, requested);
}

}  // namespace imb
