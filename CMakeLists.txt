cmake_minimum_required(VERSION 3.20)
project(slosh VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Header-only dynamics and control of space vehicles with liquid fuel slosh")

# Must come before any use of CMAKE_INSTALL_* (e.g. the INSTALL_INTERFACE include dir below).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(SLOSH_IS_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(SLOSH_IS_TOP_LEVEL ON)
endif()

option(SLOSH_BUILD_TESTS "Build the slosh test suite" ${SLOSH_IS_TOP_LEVEL})
option(SLOSH_BUILD_EXAMPLES "Build the slosh example programs" ${SLOSH_IS_TOP_LEVEL})
option(SLOSH_BUILD_BENCHMARKS "Build the slosh benchmarks" ${SLOSH_IS_TOP_LEVEL})
option(SLOSH_WITH_CVODE "Provide slosh::cvode (needs SUNDIALS 6.4 CVODE)" ON)
option(SLOSH_INSTALL "Generate slosh's install rules (headers + CMake package)" ${SLOSH_IS_TOP_LEVEL})
set(SLOSH_INSTALL_CMAKEDIR "${CMAKE_INSTALL_DATADIR}/cmake/slosh" CACHE STRING
    "Install directory (relative to the prefix) of sloshConfig.cmake and the export files")

# Dependency requirements, shared with the installed sloshConfig.cmake (keep them in one place).
set(SLOSH_EIGEN3_MIN_VERSION 3.4)
set(SLOSH_SUNDIALS_MIN_VERSION 6.4)
set(SLOSH_SUNDIALS_COMPONENTS cvode nvecserial sunmatrixdense sunlinsoldense)

find_package(Eigen3 ${SLOSH_EIGEN3_MIN_VERSION} REQUIRED NO_MODULE)

add_library(slosh INTERFACE)
add_library(slosh::slosh ALIAS slosh)
target_compile_features(slosh INTERFACE cxx_std_20)
target_include_directories(slosh INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(slosh INTERFACE Eigen3::Eigen)

if(SLOSH_WITH_CVODE)
  find_package(SUNDIALS ${SLOSH_SUNDIALS_MIN_VERSION} REQUIRED
               COMPONENTS ${SLOSH_SUNDIALS_COMPONENTS})
  add_library(slosh_cvode INTERFACE)
  add_library(slosh::cvode ALIAS slosh_cvode)
  set_target_properties(slosh_cvode PROPERTIES EXPORT_NAME cvode)
  target_link_libraries(slosh_cvode INTERFACE slosh SUNDIALS::cvode SUNDIALS::nvecserial
                        SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)
endif()

# Strict warnings for the project's own targets only (never propagated to consumers,
# never installed or exported).
add_library(slosh_warnings INTERFACE)
target_compile_options(slosh_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Werror)
# GCC 12 reports false -Warray-bounds/-Wstringop-overflow positives inside inlined Eigen code
# (GCC bugs 106247, 105593; Eigen issue 2506); keep every other warning fatal. Real
# out-of-bounds accesses are still caught at run time by the `asan` preset.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12)
  target_compile_options(slosh_warnings INTERFACE -Wno-array-bounds -Wno-stringop-overflow)
endif()

# --- Install / export -------------------------------------------------------------------------
# Two export sets: sloshTargets.cmake (slosh::slosh, needs only Eigen) and
# sloshCvodeTargets.cmake (slosh::cvode, needs SUNDIALS). sloshConfig.cmake loads the second one
# only when the `cvode` component is requested, so `find_package(slosh)` never needs SUNDIALS.
if(SLOSH_INSTALL)
  install(DIRECTORY "${PROJECT_SOURCE_DIR}/include/slosh"
          DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")

  install(TARGETS slosh EXPORT sloshTargets)
  install(EXPORT sloshTargets
          FILE sloshTargets.cmake
          NAMESPACE slosh::
          DESTINATION "${SLOSH_INSTALL_CMAKEDIR}")

  if(SLOSH_WITH_CVODE)
    install(TARGETS slosh_cvode EXPORT sloshCvodeTargets)
    install(EXPORT sloshCvodeTargets
            FILE sloshCvodeTargets.cmake
            NAMESPACE slosh::
            DESTINATION "${SLOSH_INSTALL_CMAKEDIR}")
  endif()

  configure_package_config_file(
    "${PROJECT_SOURCE_DIR}/cmake/sloshConfig.cmake.in"
    "${PROJECT_BINARY_DIR}/sloshConfig.cmake"
    INSTALL_DESTINATION "${SLOSH_INSTALL_CMAKEDIR}")
  # 0.x: under semantic versioning every minor release may break the API, so a request for
  # 0.1 must accept 0.1.z only (SameMinorVersion). Switch to SameMajorVersion at 1.0.
  # Header-only: the package is architecture independent.
  write_basic_package_version_file(
    "${PROJECT_BINARY_DIR}/sloshConfigVersion.cmake"
    VERSION "${PROJECT_VERSION}"
    COMPATIBILITY SameMinorVersion
    ARCH_INDEPENDENT)
  install(FILES "${PROJECT_BINARY_DIR}/sloshConfig.cmake"
                "${PROJECT_BINARY_DIR}/sloshConfigVersion.cmake"
          DESTINATION "${SLOSH_INSTALL_CMAKEDIR}")
  install(FILES "${PROJECT_SOURCE_DIR}/LICENSE"
          DESTINATION "${CMAKE_INSTALL_DATADIR}/doc/slosh")
endif()

# --- Sub-projects (only built when slosh is the top-level project, unless asked for) ---------
if(SLOSH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(SLOSH_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

if(SLOSH_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
