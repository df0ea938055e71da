# imb_campaign: `imb campaign`, the fault-injection campaign over the host target.
add_library(imb_campaign STATIC
  campaign_command.cpp
  campaign_runner.cpp
  campaign_cells.cpp
  campaign_report.cpp
  campaign_plot.cpp
  campaign_options.cpp
  runtime_overrides.cpp)
target_compile_options(imb_campaign PRIVATE ${IMBRT_WARNINGS})
# A plant's scenario folder is relative to the source tree (campaign_runner.cpp).
target_compile_definitions(imb_campaign PRIVATE IMBRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(imb_campaign PUBLIC imbrt_fault_host imb_blob imb_common CLI11::CLI11 PkgConfig::TOMLPP)
