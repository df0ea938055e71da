// `imb campaign`'s plant: the one the blob is for, selected through the
// registry (tools/plants/), with its scenario folder. Everything else is
// generic over the plant (campaign_run.hpp).
#include <filesystem>

#include "tools/blob/blob_codec.hpp"
#include "tools/blob/plant_check.hpp"
#include "tools/campaign/campaign_run.hpp"
#include "tools/plants/plant_dispatch.hpp"

namespace imb::campaign {

fault::ChannelNames plant_channels(const std::string& plant_id) {
  return plants::visit_plant(plant_id, []<class P>() { return fault::channel_names_of<typename P::Profile>(); });
}

std::string plant_scenario_dir(const std::string& plant_id) {
  return plants::visit_plant(plant_id, []<class P>() {
    const std::filesystem::path dir = P::kScenarioDir[0] != '\0'
                                          ? std::filesystem::path(P::kScenarioDir)
                                          : std::filesystem::path("core/plants") / P::kId / "scenarios";
    return dir.is_absolute() ? dir.string() : (std::filesystem::path(IMBRT_SOURCE_DIR) / dir).string();
  });
}

std::string default_scenario_set(const std::string& plant_id) {
  return plant_scenario_dir(plant_id) + "/default_set.toml";
}

fault::ChannelNames host_plant_channels() { return plant_channels(plants::default_plant_id()); }

std::string host_plant_default_scenarios() { return default_scenario_set(plants::default_plant_id()); }

std::string campaign_plant(const CampaignOptions& opt) {
  check_requested_plant(opt.plant);
  return std::string(blob_plant(read_file(opt.blob_path), opt.blob_path, opt.plant).plant_id);
}

CampaignResult run_campaign(const CampaignOptions& opt) {
  const std::string id = campaign_plant(opt);
  return plants::visit_plant(id, [&]<class P>() {
    return run_campaign<typename P::Profile, typename P::Sim>(opt, default_scenario_set(id));
  });
}

}  // namespace imb::campaign
