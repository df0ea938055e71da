# Host-in-the-loop: the firmware under QEMU on one end of the link, the plant
# here (targets/hil/hil_episode.hpp). A library, driven by tests/hil.
add_library(imbrt_hil STATIC qemu_link.cpp)
target_include_directories(imbrt_hil PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(imbrt_hil PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(imbrt_hil PUBLIC imbrt_fault_host imbrt_hal imbrt_sodium)  # imbrt_sodium: deploy_receiver.hpp verifies
