# `cmake --install`: core/, hal/ and sim/ (header-only), the host libraries a
# program with its own plant links (trainer, fault campaign and what they
# use), the toolchain files and the mps2 board support (startup, linker
# script, semihosting), with a CMake package (imbrtConfig.cmake):
#
#   find_package(imbrt CONFIG REQUIRED)
#   target_link_libraries(app PRIVATE imbrt::train imbrt::campaign)   # host
#   imbrt_add_mps2_firmware(fw main.cpp)                              # cross build
#
# Layout under the prefix: include/{core,hal,sim,tools,targets}/..., lib/
# (static libraries), lib/cmake/imbrt/ (the package), share/imbrt/
# (toolchains/, mps2/, scenarios/). examples/own-plant/ is a project that uses
# it; tests/install/ builds and runs it against a fresh prefix.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(IMBRT_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/imbrt)
set(IMBRT_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/imbrt)

# target -> its name in the package (imbrt::<name>), also an ALIAS in-tree.
set(imbrt_core_targets imbrt_core:core imbrt_hal:hal)
set(imbrt_host_targets imb_common:common imb_blob:blob imb_train:train imbrt_fault_host:fault_host
                       imb_campaign:campaign)
foreach(pair IN LISTS imbrt_core_targets imbrt_host_targets)
  string(REPLACE ":" ";" pair ${pair})
  list(GET pair 0 target)
  list(GET pair 1 name)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  add_library(imbrt::${name} ALIAS ${target})
endforeach()
list(TRANSFORM imbrt_core_targets REPLACE ":.*" "")
list(TRANSFORM imbrt_host_targets REPLACE ":.*" "")

install(TARGETS ${imbrt_core_targets} EXPORT imbrtCoreTargets)
install(TARGETS ${imbrt_host_targets} EXPORT imbrtHostTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT imbrtCoreTargets NAMESPACE imbrt:: DESTINATION ${IMBRT_INSTALL_CMAKEDIR})
install(EXPORT imbrtHostTargets NAMESPACE imbrt:: DESTINATION ${IMBRT_INSTALL_CMAKEDIR})

# Headers, in the tree's layout (every include names its layer).
install(DIRECTORY core hal sim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
foreach(dir tools/common tools/plants tools/blob tools/train tools/campaign targets/fault_host)
  install(DIRECTORY ${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/${dir} FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(FILES targets/run_cycle.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/targets)
# Board support, generic over the application: startup and linker script as
# sources (share/), the headers they include (include/).
install(FILES targets/mps2/semihosting.hpp targets/mps2/stack_paint.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/targets/mps2)
install(FILES targets/mps2/startup.cpp targets/mps2/mps2.ld DESTINATION ${IMBRT_INSTALL_DATADIR}/mps2)
install(DIRECTORY toolchains/ DESTINATION ${IMBRT_INSTALL_DATADIR}/toolchains)
install(DIRECTORY targets/fault_host/scenarios/ DESTINATION ${IMBRT_INSTALL_DATADIR}/scenarios)

configure_package_config_file(cmake/package/imbrtConfig.cmake.in ${CMAKE_BINARY_DIR}/package/imbrtConfig.cmake
  INSTALL_DESTINATION ${IMBRT_INSTALL_CMAKEDIR}
  PATH_VARS IMBRT_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/package/imbrtConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_BINARY_DIR}/package/imbrtConfig.cmake ${CMAKE_BINARY_DIR}/package/imbrtConfigVersion.cmake
              cmake/package/imbrtFirmware.cmake cmake/bytes_to_c.cmake
        DESTINATION ${IMBRT_INSTALL_CMAKEDIR})
