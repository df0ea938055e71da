# One test folder per source folder. Every test binary links GTest::gtest_main.
include(GoogleTest)
foreach(area core common blob train experiments control targets embedded layering cli docs)
  add_subdirectory(${area})
endforeach()
