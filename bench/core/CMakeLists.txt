# Inference micro-benchmarks of the compiled cart-pole networks.
add_executable(bench_inference bench_inference.cpp)
target_compile_options(bench_inference PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(bench_inference PRIVATE imbrt_core benchmark::benchmark_main)

# The machine's single-core FP32 peak and clock, the denominator of
# "fraction of peak" in bench/results/inference.md (x86 only).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  add_executable(bench_peak bench_peak.cpp)
  target_compile_options(bench_peak PRIVATE ${IMBRT_WARNINGS})
  target_link_libraries(bench_peak PRIVATE benchmark::benchmark_main)
endif()
