# Host-side tooling. Each area is a static library that registers its own
# imb subcommands; the imb executable only dispatches.
# Helpers shared by the areas (no subcommands of their own).
add_subdirectory(common)
add_subdirectory(blob)
add_subdirectory(sign)
add_subdirectory(train)
add_subdirectory(experiments)
add_subdirectory(campaign)
add_subdirectory(hil)
add_subdirectory(deploy)

add_executable(imb imb/main.cpp)
target_compile_options(imb PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(imb PRIVATE CLI11::CLI11 imb_blob imb_train imb_experiments imb_campaign imb_hil imb_deploy imb_sign)
