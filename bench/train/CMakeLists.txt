# Trainer throughput: environment steps per second with one critic and one
# actor update per step (batch 256, 64-64 networks), single thread.
add_executable(bench_train training_throughput_bench.cpp)
target_compile_options(bench_train PRIVATE ${IMBRT_WARNINGS} $<$<CONFIG:Release>:-O3>)
target_link_libraries(bench_train PRIVATE imb_train benchmark::benchmark)
