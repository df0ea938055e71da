# Firmware images for QEMU's mps2 boards, built only in a cross build:
#   cmake -S . -B build/m4 -G Ninja -DCMAKE_TOOLCHAIN_FILE=toolchains/arm-none-eabi-cortex-m4.cmake
# Each image is also a ctest test run under QEMU (CMAKE_CROSSCOMPILING_EMULATOR).
add_library(mps2_startup OBJECT startup.cpp)
target_link_libraries(mps2_startup PUBLIC imbrt_core)
target_compile_options(mps2_startup PRIVATE -O2 -fstack-usage -fcallgraph-info=su)
# No compiler cache for these objects: a cache hit restores the object but not
# -fcallgraph-info's .ci file, and the static stack check needs it.
set_target_properties(mps2_startup PROPERTIES CXX_COMPILER_LAUNCHER "" C_COMPILER_LAUNCHER "")

# imbrt_firmware(name [NO_TEST] sources...): NO_TEST for firmware that needs a
# host on its UART (run by tests/hil instead).
function(imbrt_firmware name)
  cmake_parse_arguments(fw "NO_TEST" "" "" ${ARGN})
  add_executable(${name} ${fw_UNPARSED_ARGUMENTS} $<TARGET_OBJECTS:mps2_startup>)
  set_target_properties(${name} PROPERTIES SUFFIX ".elf")
  target_link_libraries(${name} PRIVATE imbrt_core)
  # .su/.ci files (frame sizes and call graph) for scripts/stack_worst_case.py.
  target_compile_options(${name} PRIVATE -O2 ${IMBRT_WARNINGS} -fstack-usage -fcallgraph-info=su)
  set_target_properties(${name} PROPERTIES CXX_COMPILER_LAUNCHER "" C_COMPILER_LAUNCHER "")  # as mps2_startup
  target_link_options(${name} PRIVATE -T${CMAKE_CURRENT_SOURCE_DIR}/mps2.ld -Wl,-Map=${name}.map)
  add_custom_command(TARGET ${name} POST_BUILD COMMAND arm-none-eabi-size $<TARGET_FILE:${name}>)
  if(NOT fw_NO_TEST)
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES TIMEOUT 120)
  endif()
endfunction()

imbrt_firmware(fw_smoke smoke.cpp)

# The plant the firmware applications (fw_link_loop, fw_cost, fw_golden,
# fw_control_loop) control: the one
# place a firmware build names it, as a folder under core/plants/; the
# sources see it through the generated firmware_plant.hpp (imbrt::firmware::Plant).
set(IMBRT_FIRMWARE_PLANT cartpole CACHE STRING "plant the firmware controls (a folder under core/plants/)")
if(NOT EXISTS ${PROJECT_SOURCE_DIR}/core/plants/${IMBRT_FIRMWARE_PLANT}/profile.hpp)
  message(FATAL_ERROR "IMBRT_FIRMWARE_PLANT=${IMBRT_FIRMWARE_PLANT}: no core/plants/${IMBRT_FIRMWARE_PLANT}/profile.hpp")
endif()
configure_file(firmware_plant.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/firmware_plant.hpp @ONLY)

# Firmware that carries blobs needs the host's `imb blob to-c` (IMBRT_HOST_IMB).
set(IMBRT_HOST_IMB "" CACHE FILEPATH "host imb executable, for imb blob to-c")
if(IMBRT_HOST_IMB)
  set(gen ${CMAKE_CURRENT_BINARY_DIR}/generated)
  file(MAKE_DIRECTORY ${gen})
  foreach(kind float fixed)
    set(blob ${PROJECT_SOURCE_DIR}/tests/data/example_actor_${kind}.imb)
    add_custom_command(OUTPUT ${gen}/blob_${kind}.c ${gen}/blob_${kind}.h
      COMMAND ${IMBRT_HOST_IMB} blob to-c ${blob} --name blob_${kind} --out ${gen}/blob_${kind}.c
      DEPENDS ${blob} ${IMBRT_HOST_IMB} VERBATIM)
  endforeach()
  # The probe states come from the same CSV the host feeds to `imb infer`.
  file(STRINGS ${PROJECT_SOURCE_DIR}/tests/data/probe_states.csv probe_rows)
  set(probe_init "")
  foreach(row IN LISTS probe_rows)
    string(REPLACE "," ", " row "${row}")
    string(APPEND probe_init "    {${row}},\n")
  endforeach()
  list(LENGTH probe_rows probe_count)
  file(WRITE ${gen}/probe_states.h "// Generated from tests/data/probe_states.csv. Do not edit.\n#pragma once\n#include <array>\ninline constexpr std::array<std::array<float, 4>, ${probe_count}> kProbes{{\n${probe_init}}};\n")
  # Fixed16 golden vectors of the firmware plant, the same files the host and
  # aarch64 tests read (tests/data/golden_fixed16.cmake); no golden set: no fw_golden.
  include(${PROJECT_SOURCE_DIR}/tests/data/golden_fixed16.cmake)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/data/golden_fixed16.cmake)
  if(DEFINED imbrt_golden_fixed16_${IMBRT_FIRMWARE_PLANT})
    list(GET imbrt_golden_fixed16_${IMBRT_FIRMWARE_PLANT} 0 golden_blob)
    list(GET imbrt_golden_fixed16_${IMBRT_FIRMWARE_PLANT} 1 golden_csv)
    set(golden_blob ${PROJECT_SOURCE_DIR}/tests/data/${golden_blob})
    set(golden_csv ${PROJECT_SOURCE_DIR}/tests/data/${golden_csv})
    add_custom_command(OUTPUT ${gen}/blob_golden_fixed.c ${gen}/blob_golden_fixed.h
      COMMAND ${IMBRT_HOST_IMB} blob to-c ${golden_blob} --name blob_golden_fixed --out ${gen}/blob_golden_fixed.c
      DEPENDS ${golden_blob} ${IMBRT_HOST_IMB} VERBATIM)
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${golden_csv})
    # Rows "network,vector,outputs…": each network's output count from its rows.
    file(STRINGS ${golden_csv} golden_rows REGEX "^(actor|ve),")
    foreach(net actor ve)
      set(golden_${net} "")
      set(golden_${net}_out 0)
    endforeach()
    foreach(row IN LISTS golden_rows)
      string(REGEX MATCH "^(actor|ve)" net "${row}")
      string(REGEX REPLACE "^(actor|ve),[0-9]+," "" outputs "${row}")
      string(REPLACE "," ";" output_list "${outputs}")
      list(LENGTH output_list golden_${net}_out)
      string(REPLACE "," ", " outputs "${outputs}")
      string(APPEND golden_${net} "    {${outputs}},\n")
    endforeach()
    file(WRITE ${gen}/golden_fixed16.h "// Generated from ${golden_csv}. Do not edit.\n#pragma once\n#include <array>\n#include <cstdint>\n#include \"targets/mps2/golden_inputs.hpp\"\ninline constexpr std::array<std::array<std::int32_t, ${golden_actor_out}>, imbrt::golden::kVectors> kGoldenActor{{\n${golden_actor}}};\ninline constexpr std::array<std::array<std::int32_t, ${golden_ve_out}>, imbrt::golden::kVectors> kGoldenVe{{\n${golden_ve}}};\n")
    imbrt_firmware(fw_golden fw_golden.cpp ${gen}/blob_golden_fixed.c)
    target_include_directories(fw_golden PRIVATE ${gen})
  else()
    message(STATUS "no Fixed16 golden set for plant ${IMBRT_FIRMWARE_PLANT} (tests/data/golden_fixed16.cmake): fw_golden skipped")
  endif()

  imbrt_firmware(fw_core_selftest fw_core_selftest.cpp ${gen}/blob_float.c ${gen}/blob_fixed.c)
  target_include_directories(fw_core_selftest PRIVATE ${gen})
  # The trained blob and its fixed-point twin (quantised here by the host imb),
  # by default the firmware plant's committed one. `imb hil --blob B` builds
  # with B, in a folder of its own.
  set(IMBRT_TRAINED_BLOB ${PROJECT_SOURCE_DIR}/tests/data/trained_${IMBRT_FIRMWARE_PLANT}.imb CACHE FILEPATH
      "float blob the blob-carrying control firmware embeds (for IMBRT_FIRMWARE_PLANT)")
  set(trained ${IMBRT_TRAINED_BLOB})
  add_custom_command(OUTPUT ${gen}/trained_fixed.imb
    COMMAND ${IMBRT_HOST_IMB} blob quantize ${trained} ${gen}/trained_fixed.imb
    DEPENDS ${trained} ${IMBRT_HOST_IMB} VERBATIM)
  add_custom_command(OUTPUT ${gen}/blob_trained_float.c ${gen}/blob_trained_float.h
    COMMAND ${IMBRT_HOST_IMB} blob to-c ${trained} --name blob_trained_float --out ${gen}/blob_trained_float.c
    DEPENDS ${trained} ${IMBRT_HOST_IMB} VERBATIM)
  add_custom_command(OUTPUT ${gen}/blob_trained_fixed.c ${gen}/blob_trained_fixed.h
    COMMAND ${IMBRT_HOST_IMB} blob to-c ${gen}/trained_fixed.imb --name blob_trained_fixed --out ${gen}/blob_trained_fixed.c
    DEPENDS ${gen}/trained_fixed.imb ${IMBRT_HOST_IMB} VERBATIM)
  # The closed loop on the chip runs the plant's simulation (sim/<plant>.hpp),
  # from the start state its namespace firmware_demo::<plant> gives.
  file(STRINGS ${PROJECT_SOURCE_DIR}/sim/${IMBRT_FIRMWARE_PLANT}.hpp demo REGEX "^namespace firmware_demo::")
  if(demo)
    configure_file(firmware_simulation.hpp.in ${gen}/firmware_simulation.hpp @ONLY)
    imbrt_firmware(fw_control_loop fw_control_loop.cpp ${gen}/blob_trained_float.c ${gen}/blob_trained_fixed.c)
    target_include_directories(fw_control_loop PRIVATE ${gen})
  else()
    message(STATUS "sim/${IMBRT_FIRMWARE_PLANT}.hpp has no firmware_demo::${IMBRT_FIRMWARE_PLANT}: fw_control_loop skipped")
  endif()
  # Lockstep over UART0 with the plant on the host: run by tests/hil (targets/hil).
  # Deploys are verified with the public key built in (deploy_key.h, from
  # IMBRT_DEPLOY_PUBLIC_KEY: a file of `imb key new`); docs/security.md.
  include(${PROJECT_SOURCE_DIR}/cmake/deploy_key.cmake)
  include(${PROJECT_SOURCE_DIR}/cmake/libsodium_verify.cmake)
  imbrt_firmware(fw_link_loop NO_TEST fw_link_loop.cpp ${gen}/blob_trained_float.c ${gen}/blob_trained_fixed.c)
  target_include_directories(fw_link_loop PRIVATE ${gen})
  target_link_libraries(fw_link_loop PRIVATE imbrt_sodium)
  # Instructions of the signature check and of a signed deploy on the device
  # (QEMU -icount: scripts/bench_deploy.sh), with a throwaway key made here.
  add_custom_command(OUTPUT ${gen}/bench.key ${gen}/bench.key.pub
    COMMAND ${CMAKE_COMMAND} -E rm -f ${gen}/bench.key ${gen}/bench.key.pub
    COMMAND ${IMBRT_HOST_IMB} key new ${gen}/bench.key DEPENDS ${IMBRT_HOST_IMB} VERBATIM)
  add_custom_command(OUTPUT ${gen}/bench_signed.imb
    COMMAND ${IMBRT_HOST_IMB} blob sign ${trained} ${gen}/bench_signed.imb --key ${gen}/bench.key --security-version 1
    DEPENDS ${trained} ${gen}/bench.key ${IMBRT_HOST_IMB} VERBATIM)
  foreach(pair bench_signed:bench_signed.imb bench_public_key:bench.key.pub)
    string(REPLACE ":" ";" pair ${pair})
    list(GET pair 0 name)
    list(GET pair 1 file)
    add_custom_command(OUTPUT ${gen}/${name}.cpp
      COMMAND ${CMAKE_COMMAND} -DIN=${gen}/${file} -DOUT=${gen}/${name}.cpp -DNAME=${name}
              -P ${PROJECT_SOURCE_DIR}/cmake/bytes_to_c.cmake
      DEPENDS ${gen}/${file} ${PROJECT_SOURCE_DIR}/cmake/bytes_to_c.cmake VERBATIM)
  endforeach()
  imbrt_firmware(fw_bench_verify NO_TEST fw_bench_verify.cpp ${gen}/blob_trained_float.c ${gen}/bench_signed.cpp
                 ${gen}/bench_public_key.cpp)
  target_include_directories(fw_bench_verify PRIVATE ${gen})
  target_link_libraries(fw_bench_verify PRIVATE imbrt_sodium)

  # The deploy firmware's code without weights, Ed25519 verification included:
  # measured 42,851 B on the M4 (libsodium's part 21,852 B at -Os -flto;
  # 19,672 B before signatures) and 44,171 B on the M3 (20,868 B before), plus
  # a margin, so growth fails; issue 23's goal, 24 KiB, is not met
  # (docs/security.md, bench/results/verify_size.md).
  set(link_loop_flash_budget_cortex-m4 44032)
  set(link_loop_flash_budget_cortex-m3 45568)
  add_test(NAME fw_link_loop_flash_budget
           COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/flash_budget.py $<TARGET_FILE:fw_link_loop>
                   --max ${link_loop_flash_budget_${CMAKE_SYSTEM_PROCESSOR}})

  # One image per number type, for scripts/cost_report.sh (sizes, stack, step
  # instructions in every mode); also a ctest: every mode must be reached.
  # Budgets (docs/embedded-cost.md): what was measured plus a margin, so that
  # growth fails the build; the goals are far lower. Static RAM is checked by
  # the linker (mps2.ld), the stack by the static call graph (a ctest) and by
  # painting at run time (the image fails if its high-water mark exceeds it).
  # Weights are read in place from flash (CartpoleNetworksInPlace): RAM holds
  # the network objects (pointers, Q-formats, normalisation) and the harness.
  set(ram_budget_float 832)     # measured 784 B (.data + .bss, the VE bound in the metadata included; 38,128 B when the weights were copied)
  set(ram_budget_fixed 960)     # measured 928 B (20,800 B copied)
  # Flash without the weights and the measurement harness (runtime, fault
  # logic, the networks' code, the loader): issue 11's goal, 16 KiB, is the
  # budget (ctest fw_cost_*_flash_budget, scripts/flash_budget.py).
  set(flash_budget 16384)
  set(stack_budget 2432)        # the static worst case (2,240 B, Cortex-M4 Fixed16: validating the blob) plus a margin: bench/results/embedded-cost.md
  # Constant time: the largest difference in instructions between two control
  # steps of the mode script (any mode, any verdict), per CPU and number type;
  # ctest fw_cost_*_step_spread (scripts/step_spread.py, QEMU -icount) fails
  # above it. On the M4, Fixed16 costs the same in every mode and for every
  # value (0: no data-dependent branch left in core/nn's integer path, the
  # float->Q16 entry included); float keeps 5 instructions: the actor's output
  # tanh (Eigen's generic_fast_tanh_float clamps its argument with a branch).
  # The M3 has no FPU: every float operation is a libgcc call whose cost
  # depends on the operands (the whole step for float, the Q16 entry and the
  # control logic for Fixed16), so there the bound is the measured spread plus
  # ~15 %. Measured values: bench/results/embedded-cost.md; docs/embedded-cost.md.
  # Issue 22's channel isolation (two innovation tests and a CUSUM update a
  # step, ~40 float operations) took the M3 Fixed16 spread from 2,244 to 3,544
  # (the first step's operands are zeros, libgcc's fast path); M3 float 33,897.
  set(step_spread_cortex-m4_float 5)
  set(step_spread_cortex-m4_fixed 0)
  set(step_spread_cortex-m3_float 41000)
  set(step_spread_cortex-m3_fixed 4100)
  foreach(kind float fixed)
    imbrt_firmware(fw_cost_${kind} fw_cost.cpp ${gen}/blob_trained_${kind}.c)
    target_include_directories(fw_cost_${kind} PRIVATE ${gen})
    target_compile_definitions(fw_cost_${kind} PRIVATE IMBRT_COST_FIXED=$<STREQUAL:${kind},fixed>
                               IMBRT_STACK_BUDGET=${stack_budget})
    target_link_options(fw_cost_${kind} PRIVATE -Wl,--defsym=__imbrt_ram_budget=${ram_budget_${kind}}
                        -Wl,--defsym=__imbrt_stack_budget=${stack_budget})
    add_test(NAME fw_cost_${kind}_static_stack
             COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/stack_worst_case.py $<TARGET_FILE:fw_cost_${kind}>
                     --ci ${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/fw_cost_${kind}.dir
                     --ci ${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/mps2_startup.dir
                     --root ^reset_handler$ --max ${stack_budget})
    add_test(NAME fw_cost_${kind}_step_spread
             COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/step_spread.py $<TARGET_FILE:fw_cost_${kind}>
                     --machine ${IMBRT_QEMU_MACHINE} --cpu ${IMBRT_QEMU_CPU}
                     --max-spread ${step_spread_${CMAKE_SYSTEM_PROCESSOR}_${kind}})
    set_tests_properties(fw_cost_${kind}_step_spread PROPERTIES TIMEOUT 300)
    add_test(NAME fw_cost_${kind}_flash_budget
             COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/flash_budget.py $<TARGET_FILE:fw_cost_${kind}>
                     --max ${flash_budget})
  endforeach()

  # Instruction counts need QEMU's -icount: run by scripts/bench_embedded.sh, not ctest.
  imbrt_firmware(fw_bench_inference fw_bench_inference.cpp ${gen}/blob_float.c ${gen}/blob_fixed.c)
  target_include_directories(fw_bench_inference PRIVATE ${gen})
else()
  message(STATUS "IMBRT_HOST_IMB not set: blob-carrying firmware skipped")
endif()
