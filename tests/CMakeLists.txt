# Test areas add themselves when present. Every test binary links GTest::gtest_main.
include(GoogleTest)
foreach(area core blob train control targets embedded layering cli docs link hil)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
