find_package(GTest REQUIRED)
include(GoogleTest)

# slosh_add_test(<name> SOURCES <files...> [LIBS <targets...>])
function(slosh_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE slosh::slosh slosh_warnings GTest::gtest_main ${T_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# Packaging tests (version header, find_package and add_subdirectory consumers).
add_subdirectory(consumer)
slosh_add_test(vehicle_properties_test SOURCES models/vehicle_properties_test.cpp)
