# cmake --install of this build, then examples/own-plant built and run against
# the fresh prefix (own_plant.cmake). Not in a sanitizer build: the installed
# static libraries would need the sanitizer runtime in the example too.
if(NOT IMBRT_SANITIZED)
  add_test(NAME install_own_plant
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/own_plant -DGENERATOR=${CMAKE_GENERATOR}
            -DCXX=${CMAKE_CXX_COMPILER} -DCMAKE_CTEST_COMMAND=${CMAKE_CTEST_COMMAND}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/own_plant.cmake)
  set_tests_properties(install_own_plant PROPERTIES LABELS "install;slow" TIMEOUT 900)
endif()
