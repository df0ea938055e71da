#pragma once
// The one check that a blob is for the plant a command runs: its plant_id
// and, when it carries one, its control period must be the plant's. Every
// host command that runs, converts or sends a blob for a plant calls it
// (eval, campaign, hil, deploy, infer, blob quantize / replace / to-c,
// ve fit / log / linearise / choose); the firmware has its own. inspect and upgrade read any blob. A command that
// runs any plant selects it by the blob's plant_id (blob_plant), or checks
// the blob against the plant its --plant names.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "core/blob/blob_view.hpp"
#include "core/plants/plant_profile.hpp"
#include "tools/blob/host_blob.hpp"

namespace imb {

struct PlantIdentity {
  std::string_view plant_id;
  std::uint32_t control_period_us = 0;
};

template <imbrt::PlantProfile P>
constexpr PlantIdentity identity_of() {
  return {P::kPlantId, P::kControlPeriodUs};
}

// The identity of a registered plant (tools/plants/plant_registry.hpp);
// throws plants::UnknownPlant (std::invalid_argument) for another id.
PlantIdentity plant_identity(std::string_view plant_id);

// Throws std::runtime_error "FILE: blob is for plant 'X', this command runs
// 'Y'" (or names both control periods). A control period of 0 is "not
// carried" and passes. `expected` has no default: a command takes its plant
// from its input (blob_plant below), never from the default plant.
void require_plant(std::string_view blob_plant_id, std::uint32_t blob_period_us, const std::string& file,
                   const PlantIdentity& expected);
void require_plant(const imbrt::BlobMetadata& m, const std::string& file, const PlantIdentity& expected);
void require_plant(const HostBlob& blob, const std::string& file, const PlantIdentity& expected);
// From a file's bytes: a blob the reader refuses passes here, for the
// command's own loader to report.
void require_plant(std::span<const std::uint8_t> bytes, const std::string& file,
                   const PlantIdentity& expected);

// The registered plant a blob is for: `requested` (a --plant value, the
// blob must be for it) or, when empty, the blob's own plant_id. Throws
// std::runtime_error naming the file, the blob's plant and the expected one
// for a blob of another plant than requested, of an unregistered plant or
// of another control period than its plant's; plants::UnknownPlant for an
// unknown `requested`.
PlantIdentity blob_plant(std::string_view blob_plant_id, std::uint32_t blob_period_us, const std::string& file,
                         const std::string& requested);
// The same for any input that records its plant (`kind`: "blob", "sweep",
// "run", the message's word): the one rule by which every command takes the
// plant from its input and checks it against its --plant.
PlantIdentity input_plant(std::string_view kind, std::string_view input_plant_id, std::uint32_t period_us,
                          const std::string& file, const std::string& requested);
PlantIdentity blob_plant(const HostBlob& blob, const std::string& file, const std::string& requested);
// From a file's bytes: for a blob the reader refuses, the requested (or the
// default) plant, for the command's own loader to report the blob.
PlantIdentity blob_plant(std::span<const std::uint8_t> bytes, const std::string& file, const std::string& requested);
// A command line's own mistake first: UnknownPlant (exit 2) for a
// non-empty `requested` that names no plant, before any file is read.
void check_requested_plant(const std::string& requested);

}  // namespace imb
