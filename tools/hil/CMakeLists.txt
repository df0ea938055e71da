# imb_hil: `imb hil`, host-in-the-loop campaigns with the firmware under QEMU
# (targets/hil), reported like `imb campaign` (whose report code it reuses).
add_library(imb_hil STATIC hil_command.cpp hil_firmware.cpp hil_runner.cpp hil_report.cpp hil_plant.cpp)
target_compile_options(imb_hil PRIVATE ${IMBRT_WARNINGS})
target_compile_definitions(imb_hil PRIVATE IMBRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(imb_hil PUBLIC imbrt_hil imb_campaign imb_blob imb_sign imb_common CLI11::CLI11)
