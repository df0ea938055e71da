# imb_blob: host blob codec, quantizer and the `imb blob …` / `imb infer` commands.
add_library(imb_blob STATIC
  crc32.cpp
  blob_encode.cpp
  file_io.cpp
  example_blob.cpp
  cmd_example.cpp
  blob_commands.cpp
)
target_compile_options(imb_blob PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(imb_blob PUBLIC imbrt_core CLI11::CLI11 nlohmann_json::nlohmann_json)
