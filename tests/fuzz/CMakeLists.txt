# libFuzzer targets (configure with the `fuzz` preset: clang++, -DIMBRT_FUZZ=ON);
# scripts/fuzz.sh builds and runs them all.
#   fuzz_blob_reader        arbitrary bytes -> parse_blob, load_network(s), forward passes
#   fuzz_link_decoder       bytes and sealed frames -> the link receiver, either side (counters, no replay)
#   fuzz_control_step       sample/timestamp sequences -> ControlStep (command invariants)
#   fuzz_csv_reader         text -> the blob tools' CSV reader
#   fuzz_scenario           TOML -> fault scenario and scenario-set parsers
#   fuzz_runtime_overrides  TOML -> `imb campaign` runtime overrides
#   fuzz_train_config       TOML / key=value -> the trainer's configuration
#   fuzz_run_folder         text -> `imb report`/`sweep`'s run-folder readers (episodes.csv, summary.json)
#   fuzz_deploy_receiver    BLOB_* frame sequences, session ends, torn power losses -> DeployReceiver (slot invariants)
#   fuzz_onnx_import        bytes -> `imb blob import`'s ONNX reader (shape, sizes, export/import bit for bit)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "IMBRT_FUZZ needs clang++ (libFuzzer): use the `fuzz` preset")
endif()

set(IMBRT_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)

# The host parsers are compiled into each target with the fuzz flags (so they
# are instrumented), and so is toml++: its implementation once, from source
# (toml_implementation.cpp), instead of the system's uninstrumented library.
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED tomlplusplus)
set(IMBRT_FUZZ_TOML_DEFINES TOML_HEADER_ONLY=0 TOML_SHARED_LIB=0)
add_library(fuzz_toml OBJECT toml_implementation.cpp)
target_compile_options(fuzz_toml PRIVATE -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
target_include_directories(fuzz_toml PRIVATE ${TOMLPP_INCLUDE_DIRS})
target_compile_definitions(fuzz_toml PRIVATE ${IMBRT_FUZZ_TOML_DEFINES})

function(imbrt_fuzz_target name)
  add_executable(${name} ${ARGN})
  target_compile_options(${name} PRIVATE ${IMBRT_WARNINGS} ${IMBRT_FUZZ_FLAGS})
  target_link_options(${name} PRIVATE ${IMBRT_FUZZ_FLAGS})
  target_link_libraries(${name} PRIVATE imbrt_core)
  target_include_directories(${name} PRIVATE ${TOMLPP_INCLUDE_DIRS})
  target_compile_definitions(${name} PRIVATE ${IMBRT_FUZZ_TOML_DEFINES})
  add_dependencies(${name} fuzz_seeds)
endfunction()

set(SRC ${PROJECT_SOURCE_DIR})
imbrt_fuzz_target(fuzz_blob_reader fuzz_blob_reader.cpp)
imbrt_fuzz_target(fuzz_link_decoder fuzz_link_decoder.cpp)
imbrt_fuzz_target(fuzz_control_step fuzz_control_step.cpp ${SRC}/tests/core/blob/test_blob_builder.cpp)
imbrt_fuzz_target(fuzz_csv_reader fuzz_csv_reader.cpp ${SRC}/tools/blob/csv_input.cpp)
imbrt_fuzz_target(fuzz_scenario fuzz_scenario.cpp ${SRC}/targets/fault_host/scenario.cpp $<TARGET_OBJECTS:fuzz_toml>)
imbrt_fuzz_target(fuzz_runtime_overrides fuzz_runtime_overrides.cpp ${SRC}/tools/campaign/runtime_overrides.cpp
                  $<TARGET_OBJECTS:fuzz_toml>)
imbrt_fuzz_target(fuzz_train_config fuzz_train_config.cpp ${SRC}/tools/train/train_config.cpp
                  ${SRC}/tools/train/train_plant.cpp $<TARGET_OBJECTS:fuzz_toml>)
imbrt_fuzz_target(fuzz_deploy_receiver fuzz_deploy_receiver.cpp)
target_link_libraries(fuzz_deploy_receiver PRIVATE imbrt_sodium)
find_package(nlohmann_json REQUIRED)
# run_folder.cpp also checks a finished run's blobs (finished_run_problem) and a run's plant.id
# (input_plant): the blob codec and the plant check link in.
imbrt_fuzz_target(fuzz_run_folder fuzz_run_folder.cpp ${SRC}/tools/experiments/run_folder.cpp
                  ${SRC}/tools/train/run_folder_format.cpp ${SRC}/tools/blob/file_io.cpp ${SRC}/tools/blob/plant_check.cpp
                  ${SRC}/tools/blob/blob_decode.cpp ${SRC}/tools/blob/blob_encode.cpp ${SRC}/tools/blob/blob_upgrade.cpp
                  ${SRC}/tools/common/atomic_file.cpp ${SRC}/tools/common/output_target.cpp
                  ${SRC}/tools/common/cleanup_on_signal.cpp)
target_link_libraries(fuzz_run_folder PRIVATE nlohmann_json::nlohmann_json)

# The ONNX reader and writer with Debian's (uninstrumented) ONNX protobuf classes.
find_package(Protobuf REQUIRED)
find_package(ONNX CONFIG REQUIRED)
imbrt_fuzz_target(fuzz_onnx_import fuzz_onnx_import.cpp ${SRC}/tools/blob/onnx_read.cpp
                  ${SRC}/tools/blob/onnx_read_ops.cpp ${SRC}/tools/blob/onnx_write.cpp ${SRC}/tools/blob/plant_shapes.cpp)
target_link_libraries(fuzz_onnx_import PRIVATE onnx_proto protobuf::libprotobuf)

# Seed blobs, written at build time by the tests' blob builder: valid float and
# fixed blobs, cart-pole and small shapes. (scripts/fuzz.sh seeds the text
# parsers with the repository's own scenarios, CSV files and configs.)
add_executable(make_fuzz_seeds make_fuzz_seeds.cpp ${SRC}/tests/core/blob/test_blob_builder.cpp)
target_link_libraries(make_fuzz_seeds PRIVATE imbrt_core)
set(IMBRT_FUZZ_SEEDS ${CMAKE_BINARY_DIR}/fuzz_seeds)
add_custom_command(
  OUTPUT ${IMBRT_FUZZ_SEEDS}/blob/cartpole_float.imb
  COMMAND ${CMAKE_COMMAND} -E make_directory ${IMBRT_FUZZ_SEEDS}/blob
  COMMAND make_fuzz_seeds ${IMBRT_FUZZ_SEEDS}
  DEPENDS make_fuzz_seeds
  COMMENT "Writing fuzz seed blobs")
add_custom_target(fuzz_seeds DEPENDS ${IMBRT_FUZZ_SEEDS}/blob/cartpole_float.imb)
