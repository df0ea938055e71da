# imb_sign: deploy keys and signed blobs (`imb key new`, `imb blob sign|verify`),
# and the check of an image before a deploy (imb deploy, imb hil).
add_library(imb_sign STATIC key_file.cpp host_image.cpp sign_commands.cpp)
target_compile_options(imb_sign PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(imb_sign PUBLIC imb_blob imb_common imbrt_sodium CLI11::CLI11)
