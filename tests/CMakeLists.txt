# One test folder per source folder. Every test binary links GTest::gtest_main.
include(GoogleTest)
foreach(area core common sim blob train experiments targets embedded layering cli docs link hil install)
  add_subdirectory(${area})
endforeach()
