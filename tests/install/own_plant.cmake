# The installed package as a user meets it (ctest install_own_plant):
#   1. cmake --install the build into a fresh prefix;
#   2. configure and build examples/own-plant against it (a separate project);
#   3. run it: train its own plant, test the blob, fault campaign;
#   4. cross-build its Cortex-M4F firmware with the installed toolchain file
#      and run it under QEMU (ctest of that build).
# Any failing step fails the test, naming the step.
#   cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... -DGENERATOR=... -DCXX=... -P own_plant.cmake
foreach(v BUILD_DIR SOURCE_DIR WORK_DIR GENERATOR CXX)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "own_plant.cmake: -D${v}=... missing")
  endif()
endforeach()
set(prefix ${WORK_DIR}/prefix)
set(example ${SOURCE_DIR}/examples/own-plant)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

function(step name)
  string(TIMESTAMP start "%s")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  string(TIMESTAMP end "%s")
  math(EXPR seconds "${end} - ${start}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "install_own_plant: step '${name}' failed (${rc}) after ${seconds} s")
  endif()
  message(STATUS "install_own_plant: ${name}: ok, ${seconds} s")
endfunction()

step("cmake --install into a fresh prefix" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
step("configure examples/own-plant" ${CMAKE_COMMAND} -S ${example} -B ${WORK_DIR}/host -G ${GENERATOR}
     -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_PREFIX_PATH=${prefix})
step("build examples/own-plant" ${CMAKE_COMMAND} --build ${WORK_DIR}/host)
step("own_plant: train, test, fault campaign" ${WORK_DIR}/host/own_plant ${WORK_DIR}/out)
foreach(f train/deployed.imb campaign/campaign.md campaign/campaign.csv)
  if(NOT EXISTS ${WORK_DIR}/out/${f})
    message(FATAL_ERROR "install_own_plant: own_plant wrote no ${f}")
  endif()
endforeach()
step("configure the Cortex-M4F firmware" ${CMAKE_COMMAND} -S ${example} -B ${WORK_DIR}/m4 -G ${GENERATOR}
     -DCMAKE_PREFIX_PATH=${prefix}
     -DCMAKE_TOOLCHAIN_FILE=${prefix}/share/imbrt/toolchains/arm-none-eabi-cortex-m4.cmake
     -DOWN_PLANT_BLOB=${WORK_DIR}/out/train/deployed.imb)
step("build the Cortex-M4F firmware" ${CMAKE_COMMAND} --build ${WORK_DIR}/m4)
step("run the firmware under QEMU mps2-an386" ${CMAKE_CTEST_COMMAND} --test-dir ${WORK_DIR}/m4 --output-on-failure -V)
