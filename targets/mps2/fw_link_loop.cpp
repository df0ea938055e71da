// The control loop as a separate device: the trained blob's networks inside
// core/'s control step for the firmware's plant (firmware_plant.hpp, from
// IMBRT_FIRMWARE_PLANT; it refuses blobs for another plant), fed over UART0 by the link protocol in lockstep
// (targets/mps2/link_device.hpp); the plant runs on the host
// (targets/hil/). Float networks on the Cortex-M4F, fixed point on the
// FPU-less Cortex-M3. At boot it runs the newest fully valid deploy slot
// (targets/mps2/blob_slots.hpp, the linker script's SLOTS region), else the
// built-in blob; deploys over the link switch it between two periods
// (targets/mps2/deploy_receiver.hpp), each verified with the public key
// built in (deploy_key.h, cmake/deploy_key.cmake): a release firmware takes
// only blobs signed by it, a development firmware unsigned ones too, and its
// HELLO says which. Runs until QEMU is stopped; a built-in blob that fails
// to load exits with status 2.
#include <cstddef>
#include <cstdint>
#include <span>

#include "blob_trained_fixed.h"
#include "blob_trained_float.h"
#include "deploy_key.h"
#include "firmware_plant.hpp"
#include "core/plants/plant_runtime.hpp"
#include "core/control/strategy.hpp"
#include "targets/mps2/blob_slots.hpp"
#include "targets/mps2/plant_blob_target.hpp"
#include "targets/mps2/deploy_receiver.hpp"
#include "targets/mps2/link_device.hpp"
#include "targets/mps2/semihosting.hpp"
#include "targets/mps2/uart_cmsdk.hpp"

namespace {

using Plant = imbrt::firmware::Plant;
#if defined(__ARM_FP)
using Scalar = float;
constexpr std::uint8_t kNumberType = 0;  // blob format: float32
const unsigned char* const kBlob = blob_trained_float;
const unsigned int& kBlobLen = blob_trained_float_len;
#else
using Scalar = imbrt::Fixed16;
constexpr std::uint8_t kNumberType = 1;  // blob format: fixed16
const unsigned char* const kBlob = blob_trained_fixed;
const unsigned int& kBlobLen = blob_trained_fixed_len;
#endif

constexpr std::uint32_t kFirmwareVersion = 1;
constexpr std::uint32_t kBaud = 115200;
constexpr std::uint32_t kDeployFlags = (kDevelopmentFirmware ? imbrt::link::HelloMsg::kDevelopmentFirmware : 0u) |
                                       (kDeployHasKey ? imbrt::link::HelloMsg::kVerifiesSignatures : 0u);

// Read in place from the built-in blob or the running deploy slot.
using Nets = imbrt::PlantNetworks<Plant, Scalar, imbrt::DenseViewT>;
Nets nets;

}  // namespace

extern "C" std::byte __imbrt_blob_slots_start[];  // mps2.ld
extern "C" const char __imbrt_blob_slots_size[];   // an absolute symbol: its address is the size

int main() {
  const std::span<const std::byte> bytes{reinterpret_cast<const std::byte*>(kBlob), kBlobLen};
  if (imbrt::load_plant_networks(bytes, nets) != imbrt::Status::ok) {
    mps2::write("fw_link_loop: blob failed to load\n");
    return 2;
  }
  if (!imbrt::deploy::blob_is_for_plant<Plant>(nets.metadata)) {  // its HELLO says the blob's plant
    mps2::write("fw_link_loop: the built-in blob is for another plant than the firmware's\n");
    return 2;
  }
  imbrt::deploy::BlobSlots slots(
      std::span<std::byte>(__imbrt_blob_slots_start, reinterpret_cast<std::size_t>(__imbrt_blob_slots_size)));
  using Target = imbrt::deploy::PlantBlobTarget<Plant, Scalar>;
  Target target(nets, bytes);
  const imbrt::deploy::DeployTrust trust{kDeployHasKey ? &kDeployPublicKey : nullptr, kDevelopmentFirmware};
  imbrt::deploy::DeployReceiver<Target> deploy(slots, target, trust);  // boots the newest slot that counts
  const imbrt::ControlConfigT<Plant> cfg = imbrt::apply_strategy(
      imbrt::configure_from_blob(imbrt::ControlConfigT<Plant>{}, nets.metadata), imbrt::Strategy::ve_bridging);
  using ControlStep = imbrt::PlantControlStep<Plant, Scalar, imbrt::DenseViewT>;
  ControlStep step(nets.actor, nets.ve, nets.fallback, cfg);

  mps2::CmsdkUart uart;
  uart.init(kBaud);
  imbrt::link::LinkDevice<Plant, mps2::CmsdkUart, ControlStep, imbrt::deploy::DeployReceiver<Target>>
      device(
      uart, step,
      imbrt::link::device_hello<decltype(Nets::actor), decltype(Nets::ve), decltype(Nets::fallback)>(
          kNumberType, nets.metadata, kFirmwareVersion, kDeployFlags),
      deploy);
  device.announce();
  for (;;) {
    uart.wait_for_byte();  // asleep between bytes: QEMU idles instead of spinning on the UART
    device.poll();
  }
}
