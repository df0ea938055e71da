# imb_common: helpers shared by every host command (no subcommands of their
# own): the error convention, whole-or-nothing output files, running programs
# without a shell (gnuplot, git), the strict TOML reader, provenance (build
# commit, CPU), plotting.
set(IMB_GENERATED ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_target(imb_build_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${IMB_GENERATED}/imb_build_commit.hpp
          -P ${PROJECT_SOURCE_DIR}/cmake/write_build_commit.cmake
  BYPRODUCTS ${IMB_GENERATED}/imb_build_commit.hpp
  COMMENT "Recording the build's commit")

add_library(imb_common STATIC atomic_file.cpp output_target.cpp cleanup_on_signal.cpp run_program.cpp provenance.cpp
                              gnuplot.cpp folder_lock.cpp sha256.cpp)
add_dependencies(imb_common imb_build_commit)
target_include_directories(imb_common PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(imb_common PRIVATE ${IMB_GENERATED})
target_compile_options(imb_common PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(imb_common PUBLIC PkgConfig::TOMLPP)
