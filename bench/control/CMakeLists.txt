# ns per control step (actor + VE + fallback + checks), float and Fixed16.
add_executable(bench_control_step bench_control_step.cpp)
target_compile_options(bench_control_step PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(bench_control_step PRIVATE imbrt_fault_host imb_blob benchmark::benchmark)
target_compile_definitions(bench_control_step PRIVATE
  IMBRT_DEFAULT_BLOB="${PROJECT_SOURCE_DIR}/tests/data/trained_cartpole.imb")
