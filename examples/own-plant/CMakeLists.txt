# A project with its own plant (servo/: a mass–spring–damper position servo),
# built against an installed imbrt (cmake --install), not inside imbrt's tree.
# Two builds of this one folder, as imbrt's own:
#   host:      cmake -S . -B build/host -DCMAKE_PREFIX_PATH=PREFIX
#              build/host/own_plant OUT      (train, test, fault campaign)
#   firmware:  cmake -S . -B build/m4 -DCMAKE_PREFIX_PATH=PREFIX -DOWN_PLANT_BLOB=OUT/train/deployed.imb
#                -DCMAKE_TOOLCHAIN_FILE=PREFIX/share/imbrt/toolchains/arm-none-eabi-cortex-m4.cmake
#              ctest --test-dir build/m4    (the controller on the Cortex-M4F under QEMU)
# README.md says more.
cmake_minimum_required(VERSION 3.25)
project(own_plant LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

if(CMAKE_CROSSCOMPILING)
  # The cross build's root path would hide a prefix outside it: look there too.
  list(APPEND CMAKE_FIND_ROOT_PATH ${CMAKE_PREFIX_PATH})
endif()
find_package(imbrt 0.1 CONFIG REQUIRED)
set(warnings -Wall -Wextra -Wpedantic -Werror)

if(CMAKE_CROSSCOMPILING AND CMAKE_SYSTEM_NAME STREQUAL "Generic")
  set(OWN_PLANT_BLOB "" CACHE FILEPATH "the trained blob the firmware embeds (own_plant OUT: OUT/train/deployed.imb)")
  if(NOT EXISTS "${OWN_PLANT_BLOB}")
    message(FATAL_ERROR "OWN_PLANT_BLOB: no blob at '${OWN_PLANT_BLOB}'; train one first (build/host/own_plant OUT)")
  endif()
  enable_testing()
  imbrt_bytes_to_c(${OWN_PLANT_BLOB} servo_blob ${CMAKE_CURRENT_BINARY_DIR}/servo_blob.cpp)
  imbrt_add_mps2_firmware(fw_servo firmware/fw_servo.cpp ${CMAKE_CURRENT_BINARY_DIR}/servo_blob.cpp)
  target_include_directories(fw_servo PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(fw_servo PRIVATE -O2 ${warnings})
  add_test(NAME fw_servo COMMAND fw_servo)  # under the toolchain's QEMU
  set_tests_properties(fw_servo PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION "servo: ok")
  return()
endif()

add_executable(own_plant own_plant.cpp)
target_include_directories(own_plant PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(own_plant PRIVATE OWN_PLANT_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_options(own_plant PRIVATE ${warnings})
target_link_libraries(own_plant PRIVATE imbrt::train imbrt::campaign)
