# Fault-injection host target: plant + runtime in lockstep, seeded injectors,
# TOML scenarios. A library, driven by `imb campaign` and tests/targets.
add_library(imbrt_fault_host STATIC
  scenario.cpp
  link_injector.cpp
  episode.cpp)
target_include_directories(imbrt_fault_host PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_options(imbrt_fault_host PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(imbrt_fault_host PUBLIC imbrt_hal PkgConfig::TOMLPP)
target_compile_definitions(imbrt_fault_host PUBLIC
  $<BUILD_INTERFACE:IMBRT_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenarios">
  $<INSTALL_INTERFACE:IMBRT_SCENARIO_DIR="$<INSTALL_PREFIX>/${CMAKE_INSTALL_DATADIR}/imbrt/scenarios">)
