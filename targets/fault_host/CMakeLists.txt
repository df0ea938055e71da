# Fault-injection host target: plant + runtime in lockstep, seeded injectors,
# TOML scenarios. A library, driven by `imb campaign` and tests/targets.
add_library(imbrt_fault_host STATIC
  scenario.cpp
  link_injector.cpp
  episode.cpp)
target_include_directories(imbrt_fault_host PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(imbrt_fault_host PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(imbrt_fault_host PUBLIC imbrt_hal PkgConfig::TOMLPP)
target_compile_definitions(imbrt_fault_host PUBLIC
  IMBRT_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenarios")
