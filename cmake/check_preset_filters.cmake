# The test presets' name filters must be regular expressions CMake can use: CTest applies them
# with CMake's own engine, which allows at most 9 groups, and with a regex it cannot compile it
# excludes nothing, silently (docs/development.md, "Session 19"). For every test preset with a
# filter.exclude.name or filter.include.name: at most 9 groups, and the regex compiles and
# matches the first name it lists (a flat alternation ^(A\.b|C\.d|...)$ of full test names).
# Run by the ctest house.preset_filters: cmake -DSOURCE_DIR=<repo> -P check_preset_filters.cmake
cmake_minimum_required(VERSION 3.25)
file(READ "${SOURCE_DIR}/CMakePresets.json" presets)
string(JSON count LENGTH "${presets}" testPresets)
math(EXPR last "${count} - 1")
set(failures 0)
foreach(i RANGE ${last})
  string(JSON name GET "${presets}" testPresets ${i} name)
  foreach(kind exclude include)
    string(JSON regex ERROR_VARIABLE missing GET "${presets}" testPresets ${i} filter ${kind} name)
    if(missing)
      continue()
    endif()
    string(REGEX MATCHALL "\\(" opens "${regex}")
    list(LENGTH opens groups)
    if(groups GREATER 9)
      message(SEND_ERROR "test preset '${name}': filter.${kind}.name has ${groups} groups; "
                         "CMake's regular expressions allow at most 9 (CTest would not apply it): "
                         "write it as one flat alternation of full test names")
      math(EXPR failures "${failures} + 1")
      continue()
    endif()
    # The first listed name, with its escaped dots, must match the whole regex.
    string(REGEX REPLACE "^\\^\\(([^|)]*).*$" "\\1" first "${regex}")
    string(REPLACE "\\." "." first "${first}")
    if(NOT first MATCHES "${regex}")
      message(SEND_ERROR "test preset '${name}': filter.${kind}.name does not match its own first "
                         "name '${first}'")
      math(EXPR failures "${failures} + 1")
    else()
      message(STATUS "test preset '${name}': filter.${kind}.name, ${groups} group(s), matches '${first}'")
    endif()
  endforeach()
endforeach()
if(failures GREATER 0)
  message(FATAL_ERROR "${failures} preset filter(s) CTest cannot apply")
endif()
