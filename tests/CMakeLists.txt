# Test areas add themselves when present. Every test binary links GTest::gtest_main.
include(GoogleTest)
foreach(area core sim blob train targets embedded layering cli docs)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
