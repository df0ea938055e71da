# imb_deploy: `imb deploy`, a blob over the link to the firmware under QEMU (targets/hil).
add_library(imb_deploy STATIC deploy_command.cpp)
target_compile_options(imb_deploy PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(imb_deploy PUBLIC imbrt_hil imb_hil imb_blob imb_sign imb_common CLI11::CLI11)
