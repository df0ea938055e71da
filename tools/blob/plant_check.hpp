#pragma once
// The one check that a blob is for the plant a command runs: its plant_id
// and, when it carries one, its control period must be the plant's. Every
// host command that runs, converts or sends a blob for a plant calls it
// (eval, campaign, hil, deploy, infer, blob quantize / replace / to-c); the
// firmware has its own (targets/mps2/cartpole_blob_target.hpp). inspect and
// upgrade read any blob.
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

// The default plant's (what a command runs without --plant).
PlantIdentity host_plant();

// Throws std::runtime_error "FILE: blob is for plant 'X', this command runs
// 'Y'" (or names both control periods). A control period of 0 is "not
// carried" and passes.
void require_plant(std::string_view blob_plant_id, std::uint32_t blob_period_us, const std::string& file,
                   const PlantIdentity& expected = host_plant());
void require_plant(const imbrt::BlobMetadata& m, const std::string& file, const PlantIdentity& expected = host_plant());
void require_plant(const HostBlob& blob, const std::string& file, const PlantIdentity& expected = host_plant());
// From a file's bytes: a blob the reader refuses passes here, for the
// command's own loader to report.
void require_plant(std::span<const std::uint8_t> bytes, const std::string& file,
                   const PlantIdentity& expected = host_plant());

}  // namespace imb
