# Google Benchmark programs (not tests). Areas add themselves when present.
foreach(area core train control)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
