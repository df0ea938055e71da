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

# imbrt against RTNeural, batch-1 latency (bench/results/vs-rtneural.md). The
# Eigen stand-in is always compiled in; RTNeural's own ModelT only when
# IMBRT_RTNEURAL_DIR names a checkout of github.com/jatinchowdhury18/RTNeural
# outside this repository (never needed by the product). RTNeural is compiled
# with the project's Eigen (not its bundled copy: one Eigen per binary) and
# the same flags as everything else.
set(IMBRT_RTNEURAL_DIR "" CACHE PATH "RTNeural checkout for bench_vs_rtneural (empty: the Eigen stand-in only)")
add_executable(bench_vs_rtneural bench_vs_rtneural.cpp)
# GCC 12 reports its -W(maybe-)uninitialized false positive in Eigen's AVX-512
# max() (core/nn/dense.hpp) where RTNeural's ReLU and the stand-in's inline it.
target_compile_options(bench_vs_rtneural PRIVATE ${IMBRT_WARNINGS} -Wno-uninitialized -Wno-maybe-uninitialized)
target_link_libraries(bench_vs_rtneural PRIVATE imbrt_core)
if(IMBRT_RTNEURAL_DIR)
  if(NOT EXISTS ${IMBRT_RTNEURAL_DIR}/RTNeural/ModelT.h)
    message(FATAL_ERROR "IMBRT_RTNEURAL_DIR=${IMBRT_RTNEURAL_DIR}: no RTNeural/ModelT.h there")
  endif()
  # Third-party headers: SYSTEM, so the project's warnings do not apply to them.
  target_include_directories(bench_vs_rtneural SYSTEM PRIVATE ${IMBRT_RTNEURAL_DIR} ${IMBRT_RTNEURAL_DIR}/modules/json)
  target_compile_definitions(bench_vs_rtneural PRIVATE IMBRT_WITH_RTNEURAL RTNEURAL_USE_EIGEN=1 RTNEURAL_NAMESPACE=RTNeural)
endif()
