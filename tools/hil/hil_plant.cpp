// The plant `imb hil` and `imb deploy` run: the blob's (its plant_id, through
// the plant registry), checked against the firmware's HELLO.
#include <filesystem>
#include <stdexcept>

#include "core/blob/blob_reader.hpp"
#include "tools/blob/plant_check.hpp"
#include "tools/hil/hil.hpp"
#include "tools/plants/plant_dispatch.hpp"
#include "tools/sign/host_image.hpp"

namespace imb::hil_cli {

HilPlant hil_plant_named(const std::string& id) {
  return plants::visit_plant(id, [&]<class Plant>() {
    HilPlant p;
    p.id = Plant::kId;
    p.channels = fault::channel_names_of<typename Plant::Profile>();
    // A plant's own scenario set is in its folder; the default plant's is the fault host's.
    const std::filesystem::path own = std::filesystem::path(IMBRT_SOURCE_DIR) / "core" / "plants" / p.id / "scenarios";
    p.scenario_dir = std::filesystem::is_directory(own) ? own : std::filesystem::path(IMBRT_SCENARIO_DIR);
    return p;
  });
}

HilPlant hil_plant_of(const std::string& blob_path) {
  return hil_plant_of_blob(sign::read_deployable_blob(blob_path), blob_path);
}

HilPlant hil_plant_of_blob(const std::vector<std::uint8_t>& bytes, const std::string& blob_path,
                           const std::string& requested) {
  imbrt::BlobSummary summary;
  const imbrt::Status st = imbrt::validate_blob(std::as_bytes(std::span(bytes)), summary);
  if (st != imbrt::Status::ok) throw std::runtime_error(blob_path + ": invalid blob: " + imbrt::to_string(st));
  const imbrt::BlobMetadata& m = summary.metadata;
  const std::string id(m.plant_id.data(), strnlen(m.plant_id.data(), m.plant_id.size()));
  // A registered plant at its control period, or refused naming the file.
  return hil_plant_named(std::string(blob_plant(id, m.control_period_us, blob_path, requested).plant_id));
}

std::string firmware_plant_problem(const imbrt::link::HelloMsg& hello, const std::string& plant_id,
                                   const std::string& file) {
  const std::string theirs = hil::hello_plant_id(hello);
  if (theirs == plant_id) return {};
  return file + ": blob is for plant '" + plant_id + "', the firmware runs '" + theirs + "'";
}

hil::HilResult run_plant_episode(const std::string& plant_id, hil::QemuLink& link, const hil::HilOptions& o) {
  return plants::visit_plant(plant_id, [&]<class Plant>() {
    return hil::run_hil_episode<typename Plant::Profile, typename Plant::Sim>(link, o);
  });
}

}  // namespace imb::hil_cli
