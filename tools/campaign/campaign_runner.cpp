// The plant `imb campaign` runs, until the plant registry selects it by the
// blob's plant_id: the cart-pole (its profile, its simulation, its scenario
// set). Everything else is generic over the plant (campaign_run.hpp).
#include "core/plants/cartpole/profile.hpp"
#include "sim/cartpole.hpp"
#include "tools/campaign/campaign_run.hpp"

namespace imb::campaign {

fault::ChannelNames host_plant_channels() { return fault::channel_names_of<imbrt::cartpole::Profile>(); }

std::string host_plant_default_scenarios() { return std::string(IMBRT_SCENARIO_DIR) + "/default_set.toml"; }

CampaignResult run_campaign(const CampaignOptions& opt) {
  return run_campaign<imbrt::cartpole::Profile, plant::CartPole>(opt, host_plant_default_scenarios());
}

}  // namespace imb::campaign
