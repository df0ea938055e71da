# Host targets. Embedded targets are built with toolchains/ in their own build trees.
foreach(t host fault_host hil)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${t}/CMakeLists.txt)
    add_subdirectory(${t})
  endif()
endforeach()
