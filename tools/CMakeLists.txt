# Host-side tooling. Each area is a static library that registers its own
# imb subcommands; the imb executable only dispatches.
# Helpers shared by the areas (no subcommands of their own).
add_subdirectory(common)

set(IMB_AREAS blob train campaign)
set(IMB_AREA_LIBS)
foreach(area IN LISTS IMB_AREAS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
    list(APPEND IMB_AREA_LIBS imb_${area})
  endif()
endforeach()

add_executable(imb imb/main.cpp)
target_compile_options(imb PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(imb PRIVATE CLI11::CLI11 ${IMB_AREA_LIBS})
foreach(area IN LISTS IMB_AREAS)
  if(TARGET imb_${area})
    string(TOUPPER ${area} AREA)
    target_compile_definitions(imb PRIVATE IMB_HAVE_${AREA}=1)
  endif()
endforeach()
