// The plant contracts (core/plants/plant_profile.hpp, sim/plant_sim.hpp):
// both plants satisfy them, and a profile that breaks one rule does not.
#include <gtest/gtest.h>

#include "core/plants/cartpole/profile.hpp"
#include "core/plants/pendulum/profile.hpp"
#include "sim/cartpole.hpp"
#include "sim/pendulum.hpp"

namespace {

using imbrt::PlantProfile;
using CartpoleProfile = imbrt::cartpole::Profile;

static_assert(PlantProfile<CartpoleProfile>);
static_assert(PlantProfile<imbrt::pendulum::Profile>);
static_assert(imb::plant::SimulationOf<imb::plant::CartPole, CartpoleProfile>);
static_assert(imb::plant::SimulationOf<imb::plant::Pendulum, imbrt::pendulum::Profile>);
static_assert(!imb::plant::SimulationOf<imb::plant::Pendulum, CartpoleProfile>);

struct PlantIdTooLong : CartpoleProfile {
  static constexpr const char* kPlantId = "a-plant-id-of-17c";  // the blob holds 16 bytes
};
struct NoPlantId : CartpoleProfile {
  static constexpr const char* kPlantId = "";
};
struct BrakeOutsideTheState : CartpoleProfile {
  static constexpr int kBrakeIndex = kStateDim;
};
struct ActorOfAnotherShape : CartpoleProfile {
  template <class S, template <class, int, int, imbrt::Activation> class L = imbrt::DenseT>
  using Actor = imbrt::MlpT<S, L<S, 3, 1, imbrt::Activation::tanh>>;
};
struct VeOfAnotherShape : CartpoleProfile {
  template <class S, template <class, int, int, imbrt::Activation> class L = imbrt::DenseT>
  using Ve = imbrt::pendulum::Profile::Ve<S, L>;
};
struct ZeroGuardBound : CartpoleProfile {
  static constexpr State kGuardAbs{1.8f, 0.0f, 0.15f, 1e6f};
};
struct NoPeriod : CartpoleProfile {
  static constexpr std::uint32_t kControlPeriodUs = 0;
};

static_assert(!PlantProfile<PlantIdTooLong>);
static_assert(!PlantProfile<NoPlantId>);
static_assert(!PlantProfile<BrakeOutsideTheState>);
static_assert(!PlantProfile<ActorOfAnotherShape>);
static_assert(!PlantProfile<VeOfAnotherShape>);
static_assert(!PlantProfile<ZeroGuardBound>);
static_assert(!PlantProfile<NoPeriod>);

// A fact the profile and the simulation both state must agree: the control
// period is the integration step, the action scale the actuator's range.
TEST(PlantConcept, CartpoleProfileAgreesWithItsSimulation) {
  const imb::plant::CartPoleParams p;
  EXPECT_EQ(CartpoleProfile::kControlPeriodUs, static_cast<std::uint32_t>(p.tau * 1e6 + 0.5));
  EXPECT_EQ(CartpoleProfile::kActionScale, static_cast<float>(p.force_mag));
  const CartpoleProfile::State upright = imb::plant::runtime_state<CartpoleProfile, imb::plant::CartPole>({});
  EXPECT_EQ(upright, CartpoleProfile::kEquilibrium);
}

}  // namespace
