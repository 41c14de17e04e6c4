cmake_minimum_required(VERSION 3.20)
project(slosh VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Header-only dynamics and control of space vehicles with liquid fuel slosh")

set(SLOSH_IS_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(SLOSH_IS_TOP_LEVEL ON)
endif()

option(SLOSH_BUILD_TESTS "Build the slosh test suite" ${SLOSH_IS_TOP_LEVEL})
option(SLOSH_BUILD_EXAMPLES "Build the slosh example programs" ${SLOSH_IS_TOP_LEVEL})
option(SLOSH_BUILD_BENCHMARKS "Build the slosh benchmarks" ${SLOSH_IS_TOP_LEVEL})
option(SLOSH_WITH_CVODE "Provide slosh::cvode (needs SUNDIALS 6.4 CVODE)" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_library(slosh INTERFACE)
add_library(slosh::slosh ALIAS slosh)
target_compile_features(slosh INTERFACE cxx_std_20)
target_include_directories(slosh INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(slosh INTERFACE Eigen3::Eigen)

if(SLOSH_WITH_CVODE)
  find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvode nvecserial sunmatrixdense sunlinsoldense)
  add_library(slosh_cvode INTERFACE)
  add_library(slosh::cvode ALIAS slosh_cvode)
  set_target_properties(slosh_cvode PROPERTIES EXPORT_NAME cvode)
  target_link_libraries(slosh_cvode INTERFACE slosh SUNDIALS::cvode SUNDIALS::nvecserial
                        SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)
endif()

# Strict warnings for the project's own targets only (never propagated to consumers).
add_library(slosh_warnings INTERFACE)
target_compile_options(slosh_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Werror)

if(SLOSH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
