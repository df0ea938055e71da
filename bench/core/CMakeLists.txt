# Inference micro-benchmarks of the compiled cart-pole networks.
add_executable(bench_inference bench_inference.cpp)
target_compile_options(bench_inference PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(bench_inference PRIVATE imbrt_core benchmark::benchmark_main)
