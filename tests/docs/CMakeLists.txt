# Every ```cpp block of README.md and docs/*.md, compiled, and run where it runs (issue #26;
# docs/development.md, "Code snippets in the docs"). extract_snippets.cmake writes them into one
# translation unit at configure time (one TU: the headers are parsed once for all snippets);
# CMake reconfigures, and so regenerates it, when a Markdown file, a prelude or the script
# changes, or when a docs/*.md file appears or disappears.
#   docs.snippets.markers     every ```cpp block has a valid marker (the script in check mode)
#   docs.snippets.compile     builds docs_snippets (the fixture of the run tests)
#   docs.snippets.run.<id>    runs one `run` snippet (README_md_97: README.md, fence at line 97)
#   docs.snippets.alone.<id>  a snippet that writes #include lines, compiled alone with its
#                             preludes (-fsyntax-only): the headers it names are enough
set(_snip_script "${CMAKE_CURRENT_SOURCE_DIR}/extract_snippets.cmake")
set(_snip_cpp "${CMAKE_CURRENT_BINARY_DIR}/docs_snippets.cpp")
set(_snip_list "${CMAKE_CURRENT_BINARY_DIR}/docs_snippets_list.cmake")
file(GLOB _snip_docs CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/docs/*.md")
file(GLOB _snip_preludes CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/preludes/*.hpp")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             "${PROJECT_SOURCE_DIR}/README.md" ${_snip_docs} ${_snip_preludes} "${_snip_script}")
execute_process(COMMAND "${CMAKE_COMMAND}" "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}" -DMODE=generate
                        "-DOUTPUT=${_snip_cpp}" "-DLIST_FILE=${_snip_list}" -P "${_snip_script}"
                RESULT_VARIABLE _snip_rc)
if(NOT _snip_rc EQUAL 0)
  message(FATAL_ERROR "tests/docs: extract_snippets.cmake failed (${_snip_rc})")
endif()
include("${_snip_list}")  # SLOSH_DOC_SNIPPETS_RUN, SLOSH_DOC_SNIPPETS_ALONE

# The test PCH (GoogleTest, Eigen, slosh.hpp) as for every test; slosh_instances for the
# closed loops the snippets fly, slosh::cvode for CVODE.
add_executable(docs_snippets "${_snip_cpp}")
target_link_libraries(docs_snippets PRIVATE slosh::compiled slosh_instances slosh::cvode
                      slosh_warnings GTest::gtest_main)
target_precompile_headers(docs_snippets REUSE_FROM slosh_test_pch)

add_test(NAME docs.snippets.markers
         COMMAND "${CMAKE_COMMAND}" "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}" -DMODE=check
                 -P "${_snip_script}")
add_test(NAME docs.snippets.compile
         COMMAND "${CMAKE_COMMAND}" --build "${PROJECT_BINARY_DIR}" --target docs_snippets)
set_tests_properties(docs.snippets.compile PROPERTIES FIXTURES_SETUP slosh_docs_snippets
                     TIMEOUT 600)
foreach(_id IN LISTS SLOSH_DOC_SNIPPETS_RUN)
  add_test(NAME docs.snippets.run.${_id}
           COMMAND docs_snippets "--gtest_filter=DocSnippets.${_id}")
  # Each snippet is bounded in time: the longest (a 660 s burn) takes well under a second. A
  # filter that matches no case (a stale id) must not pass.
  set_tests_properties(docs.snippets.run.${_id} PROPERTIES FIXTURES_REQUIRED slosh_docs_snippets
                       TIMEOUT 60 FAIL_REGULAR_EXPRESSION "\\] 0 tests from 0 test suites ran")
endforeach()

# In the one TU a forgotten #include is hidden by another snippet's (the campaigns.md snippet
# lacked <slosh/campaign/scenarios.hpp>): each snippet that names its headers is also compiled
# alone, front end only, in the compiled-library mode (declarations of the CARE numerics only:
# 2 to 12 s each on the 2-core VM, about 50 s of CPU for the 8 of them). Not in sanitizer
# builds: front end only, the release run covers them.
get_target_property(_snip_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
get_target_property(_snip_sundials_inc SUNDIALS::cvodes INTERFACE_INCLUDE_DIRECTORIES)
set(_snip_inc "-I${PROJECT_SOURCE_DIR}/include")
foreach(_d IN LISTS _snip_eigen_inc _snip_sundials_inc)
  if(_d)  # (Debian's SUNDIALS targets carry no include directory: its headers are in /usr/include)
    list(APPEND _snip_inc "-isystem" "${_d}")
  endif()
endforeach()
if(CMAKE_CXX_FLAGS MATCHES "sanitize")
  set(SLOSH_DOC_SNIPPETS_ALONE "")
endif()
# The consumer tests' compiler (clang++ when installed, tests/consumer/CMakeLists.txt): its front
# end takes these in about 55 % of GCC 12's time (docs/development.md), and it is a second
# compiler for the snippets.
set(_snip_cxx "${CMAKE_CXX_COMPILER}")
if(SLOSH_CONSUMER_CXX)
  set(_snip_cxx "${SLOSH_CONSUMER_CXX}")
endif()
foreach(_id IN LISTS SLOSH_DOC_SNIPPETS_ALONE)
  add_test(NAME docs.snippets.alone.${_id}
           COMMAND "${_snip_cxx}" -std=c++20 -fsyntax-only -DSLOSH_SEPARATE_COMPILATION
                   -Wall -Wextra -Wpedantic -Wshadow -Werror ${_snip_inc}
                   "${CMAKE_CURRENT_BINARY_DIR}/alone/${_id}.cpp")
  set_tests_properties(docs.snippets.alone.${_id} PROPERTIES TIMEOUT 120)
endforeach()
