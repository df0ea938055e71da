# imb_run_program: running external programs (gnuplot, git) without a shell,
# shared by every host command that renders or asks a tool.
add_library(imb_run_program STATIC run_program.cpp)
target_include_directories(imb_run_program PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(imb_run_program PRIVATE ${IMBRT_WARNINGS})
