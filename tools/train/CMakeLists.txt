# imb_train: cart-pole DDPG / IMB-DDPG trainer and the `imb train` command
# (plus the report helper's eval/sweep/report files when present).
file(GLOB IMB_TRAIN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(imb_train STATIC ${IMB_TRAIN_SOURCES})
target_compile_options(imb_train PRIVATE ${IMBRT_WARNINGS})
# The trainer's kernels are the hot path of every run: optimise them fully.
target_compile_options(imb_train PRIVATE $<$<CONFIG:Release>:-O3>)
target_link_libraries(imb_train PUBLIC imbrt_core imb_blob imb_run_program CLI11::CLI11 nlohmann_json::nlohmann_json
                      PkgConfig::TOMLPP)

execute_process(COMMAND git rev-parse --short HEAD
                WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE IMB_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT IMB_GIT_COMMIT)
  set(IMB_GIT_COMMIT unknown)
endif()
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/train_run.cpp PROPERTIES
                            COMPILE_DEFINITIONS IMB_GIT_COMMIT="${IMB_GIT_COMMIT}")
