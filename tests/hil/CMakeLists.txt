# Host-in-the-loop: the lockstep protocol in one process (test_hil), and a
# 300-step episode with the real firmware under QEMU on each mps2 board
# (test_hil_qemu; the firmware is cross-built first by scripts/hil_firmware.sh).
add_executable(test_hil test_hil_lockstep.cpp)
target_compile_options(test_hil PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(test_hil PRIVATE imbrt_hil GTest::gtest_main)
target_compile_definitions(test_hil PRIVATE IMBRT_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
gtest_discover_tests(test_hil)

add_executable(test_deploy test_deploy.cpp test_deploy_slots.cpp)
target_compile_options(test_deploy PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(test_deploy PRIVATE imbrt_hil imb_blob imb_sign GTest::gtest_main)
target_compile_definitions(test_deploy PRIVATE IMBRT_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
gtest_discover_tests(test_deploy)

# Power cut at every flash operation of a deploy, a refused deploy and a
# rollback, on the float blob and its fixed16 twin (quantised by the host imb).
add_executable(test_slot_power_cut test_slot_power_cut.cpp)
target_compile_options(test_slot_power_cut PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(test_slot_power_cut PRIVATE imbrt_hil imb_blob imb_sign GTest::gtest_main)
set(power_cut_fixed_blob ${CMAKE_CURRENT_BINARY_DIR}/trained_fixed.imb)
add_custom_command(OUTPUT ${power_cut_fixed_blob}
  COMMAND imb blob quantize ${PROJECT_SOURCE_DIR}/tests/data/trained_cartpole.imb ${power_cut_fixed_blob}
  DEPENDS imb ${PROJECT_SOURCE_DIR}/tests/data/trained_cartpole.imb VERBATIM)
add_custom_target(test_slot_power_cut_blob DEPENDS ${power_cut_fixed_blob})
add_dependencies(test_slot_power_cut test_slot_power_cut_blob)
target_compile_definitions(test_slot_power_cut PRIVATE IMBRT_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
                           IMBRT_FIXED_BLOB="${power_cut_fixed_blob}")
gtest_discover_tests(test_slot_power_cut)

# imb deploy / imb hil flags inconsistent together: refused before any QEMU (no firmware needed).
if(TARGET imb)
  add_test(NAME hil_deploy_flag_consistency
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/flag_consistency_test.sh $<TARGET_FILE:imb>)
endif()

find_program(ARM_GXX arm-none-eabi-g++)
find_program(QEMU_ARM qemu-system-arm)
if(ARM_GXX AND QEMU_ARM AND TARGET imb)
  add_executable(test_hil_qemu test_hil_qemu.cpp)
  target_compile_options(test_hil_qemu PRIVATE ${IMBRT_WARNINGS})
  target_link_libraries(test_hil_qemu PRIVATE imbrt_hil GTest::gtest_main)
  add_executable(test_hil_plant_lockstep test_hil_plant_lockstep.cpp)
  target_compile_options(test_hil_plant_lockstep PRIVATE ${IMBRT_WARNINGS})
  target_link_libraries(test_hil_plant_lockstep PRIVATE imbrt_hil GTest::gtest_main)
  add_executable(test_deploy_qemu test_deploy_qemu.cpp)
  target_compile_options(test_deploy_qemu PRIVATE ${IMBRT_WARNINGS})
  target_link_libraries(test_deploy_qemu PRIVATE imbrt_hil imb_blob imb_sign GTest::gtest_main)
  foreach(board mps2-an386:m4 mps2-an385:m3)
    string(REPLACE ":" ";" parts ${board})
    list(GET parts 0 machine)
    list(GET parts 1 cpu)
    set(fw_build ${CMAKE_BINARY_DIR}/hil-firmware/${cpu})
    add_test(NAME hil_firmware_${cpu}
             COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/hil_firmware.sh ${cpu} ${fw_build} $<TARGET_FILE:imb>)
    set_tests_properties(hil_firmware_${cpu} PROPERTIES FIXTURES_SETUP hil_fw_${cpu} LABELS embedded TIMEOUT 600)
    # The second plant's firmware (IMBRT_FIRMWARE_PLANT), imb's default for it
    # (BUILD/hil-firmware-PLANT/CPU), and a pendulum episode and the refusals across plants.
    # Its build runs `imb blob to-c` and `imb blob quantize` on the pendulum's blob: they
    # select the plant by the blob's plant_id (issue 21, the blob tools' part).
    set(pendulum_fw_build ${CMAKE_BINARY_DIR}/hil-firmware-pendulum/${cpu})
    add_test(NAME hil_firmware_pendulum_${cpu}
             COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/hil_firmware.sh ${cpu} ${pendulum_fw_build}
                     $<TARGET_FILE:imb> "" development pendulum)
    set_tests_properties(hil_firmware_pendulum_${cpu} PROPERTIES FIXTURES_SETUP hil_fw_pendulum_${cpu}
                         LABELS embedded TIMEOUT 600)
    add_test(NAME hil_plant_${machine}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hil_plant_test.sh $<TARGET_FILE:imb> ${machine} ${fw_build}
                     ${pendulum_fw_build})
    set_tests_properties(hil_plant_${machine} PROPERTIES FIXTURES_REQUIRED "hil_fw_${cpu};hil_fw_pendulum_${cpu}"
                         LABELS embedded TIMEOUT 300)
    if(cpu STREQUAL "m4")
      set(pendulum_blob ${PROJECT_SOURCE_DIR}/tests/data/trained_pendulum.imb)
    else()
      set(pendulum_blob ${pendulum_fw_build}/targets/mps2/generated/trained_fixed.imb)
    endif()
    add_test(NAME hil_plant_lockstep_${machine} COMMAND test_hil_plant_lockstep)
    set_tests_properties(hil_plant_lockstep_${machine} PROPERTIES FIXTURES_REQUIRED hil_fw_pendulum_${cpu}
      LABELS embedded TIMEOUT 300
      ENVIRONMENT "IMBRT_HIL_FIRMWARE=${pendulum_fw_build}/bin/fw_link_loop.elf;IMBRT_HIL_MACHINE=${machine};IMBRT_HIL_BLOB=${pendulum_blob}")
    add_test(NAME hil_episode_${machine} COMMAND test_hil_qemu)
    set_tests_properties(hil_episode_${machine} PROPERTIES
      FIXTURES_REQUIRED hil_fw_${cpu} LABELS embedded TIMEOUT 300
      ENVIRONMENT "IMBRT_HIL_FIRMWARE=${fw_build}/bin/fw_link_loop.elf;IMBRT_HIL_MACHINE=${machine}")
    if(cpu STREQUAL "m4")
      set(builtin_blob ${PROJECT_SOURCE_DIR}/tests/data/trained_cartpole.imb)
    else()
      set(builtin_blob ${fw_build}/targets/mps2/generated/trained_fixed.imb)
    endif()
    # imb deploy: exit 0 for the firmware's own blob (deploy, then rollback);
    # exit 1 for a blob of the other number type (refused: bad_shape).
    if(cpu STREQUAL "m4")
      set(other_blob ${fw_build}/targets/mps2/generated/trained_fixed.imb)
    else()
      set(other_blob ${PROJECT_SOURCE_DIR}/tests/data/trained_cartpole.imb)
    endif()
    add_test(NAME imb_deploy_${machine} COMMAND imb deploy --target ${machine} --firmware ${fw_build}/bin/fw_link_loop.elf
             --steps 120 --rollback ${builtin_blob})
    add_test(NAME imb_deploy_refused_${machine} COMMAND imb deploy --target ${machine}
             --firmware ${fw_build}/bin/fw_link_loop.elf --steps 120 ${other_blob})
    set_tests_properties(imb_deploy_${machine} imb_deploy_refused_${machine} PROPERTIES
      FIXTURES_REQUIRED hil_fw_${cpu} LABELS embedded TIMEOUT 300)
    set_tests_properties(imb_deploy_refused_${machine} PROPERTIES WILL_FAIL TRUE)
    if(cpu STREQUAL "m4")
      # Signed deploys to a release firmware with a throwaway key (docs/security.md).
      add_test(NAME signed_deploy_${machine}
               COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/signed_deploy_test.sh $<TARGET_FILE:imb>
                       ${CMAKE_BINARY_DIR}/hil-firmware-release/${cpu})
      set_tests_properties(signed_deploy_${machine} PROPERTIES LABELS embedded TIMEOUT 600)
    endif()
    # The PyTorch-trained actor with a log-fitted VE, deployed and run host-in-the-loop (issue 25).
    add_test(NAME pytorch_client_hil_${machine}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pytorch_client_hil_test.sh $<TARGET_FILE:imb> ${machine} ${fw_build})
    set_tests_properties(pytorch_client_hil_${machine} PROPERTIES FIXTURES_REQUIRED hil_fw_${cpu}
                         LABELS embedded TIMEOUT 300)
    add_test(NAME deploy_${machine} COMMAND test_deploy_qemu)
    set_tests_properties(deploy_${machine} PROPERTIES
      FIXTURES_REQUIRED hil_fw_${cpu} LABELS embedded TIMEOUT 600
      ENVIRONMENT "IMBRT_HIL_FIRMWARE=${fw_build}/bin/fw_link_loop.elf;IMBRT_HIL_MACHINE=${machine};IMBRT_HIL_BLOB=${builtin_blob}")
  endforeach()
  # `imb hil` itself: a short run on the M4F, and its errors.
  add_test(NAME hil_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hil_cli_test.sh $<TARGET_FILE:imb>
           ${CMAKE_BINARY_DIR}/hil-firmware/m4)
  set_tests_properties(hil_cli PROPERTIES FIXTURES_REQUIRED hil_fw_m4 LABELS embedded TIMEOUT 300)
else()
  message(WARNING "arm-none-eabi-g++, qemu-system-arm or imb missing: host-in-the-loop QEMU tests not added")
endif()
