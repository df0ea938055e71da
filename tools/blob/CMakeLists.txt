# imb_blob: host blob codec, quantizer and the `imb blob …` / `imb infer` commands.
add_library(imb_blob STATIC
  blob_encode.cpp
  blob_decode.cpp
  blob_upgrade.cpp
  plant_check.cpp
  file_io.cpp
  csv_input.cpp
  host_forward.cpp
  quantizer.cpp
  core_inference.cpp
  quantize_error.cpp
  c_array_writer.cpp
  example_blob.cpp
  cmd_inspect.cpp
  cmd_quantize.cpp
  cmd_to_c.cpp
  cmd_upgrade.cpp
  cmd_replace.cpp
  cmd_infer.cpp
  cmd_example.cpp
  plant_shapes.cpp
  onnx_read.cpp
  onnx_read_ops.cpp
  onnx_write.cpp
  cmd_import.cpp
  import_normalisation.cpp
  cmd_export_onnx.cpp
  blob_commands.cpp
)
target_compile_options(imb_blob PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(imb_blob PUBLIC imbrt_core imb_common CLI11::CLI11 nlohmann_json::nlohmann_json)
# ONNX models through Debian's generated protobuf classes (libonnx-dev:
# onnx-ml.pb.h and libonnx_proto, ONNX_ML=1 from its CMake package, found at the top).
target_link_libraries(imb_blob PRIVATE onnx_proto protobuf::libprotobuf)
