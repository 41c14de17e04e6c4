# extract_snippets.cmake -- every ```cpp block of README.md and docs/*.md into one C++ file
# (issue #26; docs/development.md, "Code snippets in the docs").
#
#   cmake -DSOURCE_DIR=<repo> -DMODE=check -P tests/docs/extract_snippets.cmake
#   cmake -DSOURCE_DIR=<repo> -DMODE=generate -DOUTPUT=<file.cpp> -DLIST_FILE=<file.cmake>
#         -P tests/docs/extract_snippets.cmake
#
# Every ```cpp (also ```c++, ```cxx) fence must follow, on the line just before it, a marker
#   <!-- snippet: run [prelude=a,b] -->       compiled, and run by ctest docs.snippets.run.<id>
#   <!-- snippet: compile [prelude=a,b] -->   compiled only
#   <!-- snippet: skip reason="..." -->       neither (text that is not C++ meant to compile)
# A prelude is tests/docs/preludes/<name>.hpp: C++ at namespace scope that provides the
# context a fragment uses (`vehicle`, `x0`, ...), placed before the snippet.
#
# check: parses every Markdown file and fails (FATAL_ERROR) listing every block without a
# marker, every malformed marker and every unknown prelude. generate: the same checks as
# warnings, then writes OUTPUT (only when its content changes, so a reconfigure does not
# rebuild), <dir of OUTPUT>/alone/<id>.cpp for each snippet that writes #include lines (it
# alone with its preludes and only their includes), and LIST_FILE, which sets
# SLOSH_DOC_SNIPPETS_RUN to the ids of the `run` snippets and SLOSH_DOC_SNIPPETS_ALONE to those
# of the alone files.
#
# The generated file: #include <gtest/gtest.h>, then every #include line of the snippets and
# preludes (in order of first appearance, once each), then per snippet
#   namespace slosh_doc_snippets::<id> { <preludes> <hoisted declarations> int snippet() {...} }
# with <id> = the file's path with [^A-Za-z0-9] as _, then _<line of the fence>, e.g.
# README_md_96, docs_api_md_73. Lines at brace depth 0 that begin with struct, class, union,
# enum, template, namespace, `using namespace` or `int main(` start a declaration that is
# hoisted to namespace scope (a local class cannot have member templates; a function cannot
# be defined in a function) and ends at the first line back at depth 0 that ends in ; or }.
# `int main(` becomes `int snippet_main(` (with `return 0;` before its closing brace, as main()
# has implicitly) and snippet() returns its value. The other lines
# form the body of snippet(), which returns 0. Each `run` snippet is a GoogleTest case
# DocSnippets.<id> expecting snippet() == 0 (an exception fails it, naming the doc and line). #line directives name the
# Markdown file and line (and the prelude file), so a compiler error points at the doc.
# Limits: braces are counted outside "strings", 'chars', // comments and one-line /* */
# comments only; a multi-line /* */ comment at depth 0 is not recognized.
cmake_minimum_required(VERSION 3.25)

if(NOT DEFINED SOURCE_DIR)
  get_filename_component(SOURCE_DIR "${CMAKE_CURRENT_LIST_DIR}/../.." ABSOLUTE)
endif()
get_filename_component(SOURCE_DIR "${SOURCE_DIR}" ABSOLUTE)
if(NOT DEFINED MODE)
  set(MODE check)
endif()
if(NOT MODE MATCHES "^(check|generate)$")
  message(FATAL_ERROR "extract_snippets: MODE must be check or generate, not '${MODE}'")
endif()
if(MODE STREQUAL "generate" AND (NOT DEFINED OUTPUT OR NOT DEFINED LIST_FILE))
  message(FATAL_ERROR "extract_snippets: MODE=generate needs -DOUTPUT=<file.cpp> -DLIST_FILE=<file.cmake>")
endif()
set(_prelude_dir "${SOURCE_DIR}/tests/docs/preludes")

# List-safe placeholders: Markdown and C++ lines contain ; [ ] which CMake lists treat specially.
string(ASCII 1 _SC)
string(ASCII 2 _LB)
string(ASCII 3 _RB)
string(ASCII 4 _BS)

# Reads a text file into the list variable <out>, one (escaped) element per line.
function(_read_lines path out)
  file(READ "${path}" _c)
  string(REPLACE "\r" "" _c "${_c}")
  string(REPLACE "\\" "${_BS}" _c "${_c}")
  string(REPLACE ";" "${_SC}" _c "${_c}")
  string(REPLACE "[" "${_LB}" _c "${_c}")
  string(REPLACE "]" "${_RB}" _c "${_c}")
  string(REGEX REPLACE "\n$" "" _c "${_c}")
  string(REPLACE "\n" ";" _c "${_c}")
  set(${out} "${_c}" PARENT_SCOPE)
endfunction()

# Net change of brace depth over one line, ignoring strings, chars and comments.
function(_brace_delta line out)
  string(REPLACE "${_BS}" "\\" _s "${line}")
  string(REGEX REPLACE "\"([^\"\\\\]|\\\\.)*\"" "\"\"" _s "${_s}")
  string(REGEX REPLACE "'([^'\\\\]|\\\\.)*'" "''" _s "${_s}")
  string(REGEX REPLACE "/\\*([^*]|\\*+[^*/])*\\*+/" "" _s "${_s}")
  string(REGEX REPLACE "//.*$" "" _s "${_s}")
  string(REGEX REPLACE "[^{]" "" _open "${_s}")
  string(REGEX REPLACE "[^}]" "" _close "${_s}")
  string(LENGTH "${_open}" _no)
  string(LENGTH "${_close}" _nc)
  math(EXPR _d "${_no} - ${_nc}")
  # The code part, for the caller's "ends in ; or }" test (; is the placeholder _SC).
  string(REGEX REPLACE "[ \t]+$" "" _s "${_s}")
  set(${out} "${_d}" PARENT_SCOPE)
  set(${out}_code "${_s}" PARENT_SCOPE)
endfunction()

set(_errors "")
set(_includes "")       # every #include line, once
set(_snippets_text "")  # the namespaces
set(_tests_text "")     # the TEST cases
set(_run_ids "")
set(_alone_ids "")
set(_n_run 0)
set(_n_compile 0)
set(_n_skip 0)

# Appends line <text> (from <file>:<ln>) to variable <var>, with a #line directive when it does
# not follow the previous line of <var> (tracked in <var>_next).
macro(_emit var file ln text)
  if(NOT "${${var}_next}" STREQUAL "${ln}")
    string(APPEND ${var} "#line ${ln} \"${file}\"\n")
  endif()
  string(APPEND ${var} "${text}\n")
  math(EXPR ${var}_next "${ln} + 1")
endmacro()

# Adds an #include line to _includes once.
macro(_add_include text)
  string(STRIP "${text}" _inc)
  string(REGEX REPLACE "^#[ \t]*include[ \t]*" "#include " _inc "${_inc}")
  string(REGEX REPLACE "[ \t]*//.*$" "" _inc "${_inc}")
  list(FIND _includes "${_inc}" _found)
  if(_found EQUAL -1)
    list(APPEND _includes "${_inc}")
  endif()
  list(FIND _snip_includes "${_inc}" _found)
  if(_found EQUAL -1)
    list(APPEND _snip_includes "${_inc}")
  endif()
endmacro()

# Splits code lines (list <lines_var>, first line number <first>, from <file>) into hoisted
# declarations and body: sets _hoist, _body, _has_main.
macro(_split_code lines_var first file)
  set(_hoist "")
  set(_hoist_next "")
  set(_body "")
  set(_body_next "")
  set(_has_main FALSE)
  set(_in_main FALSE)
  set(_own_includes FALSE)
  set(_depth 0)
  set(_hoisting FALSE)
  set(_ln ${first})
  foreach(_l IN LISTS ${lines_var})
    if(_l MATCHES "^[ \t]*#[ \t]*include[ \t]")
      _add_include("${_l}")
      set(_own_includes TRUE)
    else()
      _brace_delta("${_l}" _delta)
      if(NOT _hoisting AND _depth EQUAL 0 AND _l MATCHES
         "^[ \t]*(struct|class|union|enum|template|namespace|using[ \t]+namespace|int[ \t]+main[ \t]*\\()")
        set(_hoisting TRUE)
        if(_l MATCHES "^[ \t]*int[ \t]+main[ \t]*\\(")
          string(REGEX REPLACE "^([ \t]*)int[ \t]+main[ \t]*\\(" "\\1int snippet_main(" _l "${_l}")
          set(_has_main TRUE)
          set(_in_main TRUE)
        endif()
      endif()
      math(EXPR _depth "${_depth} + ${_delta}")
      if(_hoisting)
        if(_depth EQUAL 0 AND _delta_code MATCHES "(${_SC}|})$")
          set(_hoisting FALSE)
          if(_in_main)
            # main() returns 0 when it flows off its end; snippet_main() must say so.
            string(REGEX REPLACE "}([^}]*)$" "return 0; }\\1" _l "${_l}")
            set(_in_main FALSE)
          endif()
        endif()
        _emit(_hoist "${file}" ${_ln} "${_l}")
      else()
        _emit(_body "${file}" ${_ln} "  ${_l}")
      endif()
    endif()
    math(EXPR _ln "${_ln} + 1")
  endforeach()
  if(_hoisting OR NOT _depth EQUAL 0)
    list(APPEND _errors "${file}:${first}: unbalanced braces or an unterminated declaration")
  endif()
endmacro()

# Parses the marker text after "snippet:"; sets _kind, _preludes, _reason, _marker_error.
macro(_parse_marker text)
  set(_kind "")
  set(_preludes "")
  set(_reason "")
  set(_marker_error "")
  string(STRIP "${text}" _m)
  if(_m MATCHES "^(run|compile|skip)([ \t]|$)")
    set(_kind "${CMAKE_MATCH_1}")
    string(REGEX REPLACE "^(run|compile|skip)" "" _rest "${_m}")
    if(_rest MATCHES "reason=\"([^\"]*)\"")
      set(_reason "${CMAKE_MATCH_1}")
      string(REGEX REPLACE "reason=\"[^\"]*\"" "" _rest "${_rest}")
    endif()
    if(_rest MATCHES "prelude=([A-Za-z0-9_,]+)")
      string(REPLACE "," ";" _preludes "${CMAKE_MATCH_1}")
      string(REGEX REPLACE "prelude=[A-Za-z0-9_,]+" "" _rest "${_rest}")
    endif()
    string(STRIP "${_rest}" _rest)
    if(NOT _rest STREQUAL "")
      set(_marker_error "unknown text '${_rest}' in the marker")
    elseif(_kind STREQUAL "skip" AND _reason STREQUAL "")
      set(_marker_error "a skip marker needs reason=\"...\" (why the text is not C++ to compile)")
    elseif(_kind STREQUAL "skip" AND NOT _preludes STREQUAL "")
      set(_marker_error "a skip marker takes no prelude")
    endif()
    foreach(_p IN LISTS _preludes)
      if(NOT EXISTS "${_prelude_dir}/${_p}.hpp")
        set(_marker_error "unknown prelude '${_p}' (no tests/docs/preludes/${_p}.hpp)")
      endif()
    endforeach()
  else()
    set(_marker_error "the marker must start with run, compile or skip")
  endif()
endmacro()

# Appends prelude <name> (its #include lines go to the top) to _snippet.
macro(_emit_prelude name)
  set(_pfile "${_prelude_dir}/${name}.hpp")
  _read_lines("${_pfile}" _plines)
  set(_pln 1)
  foreach(_l IN LISTS _plines)
    if(_l MATCHES "^[ \t]*#[ \t]*include[ \t]")
      _add_include("${_l}")
    elseif(NOT _l MATCHES "^[ \t]*#[ \t]*pragma[ \t]+once")
      _emit(_snippet "${_pfile}" ${_pln} "${_l}")
    endif()
    math(EXPR _pln "${_pln} + 1")
  endforeach()
endmacro()

# One snippet: <lines_var> the code lines (indentation of the fence removed), <first> the
# Markdown line of its first code line.
macro(_add_snippet file rel fence_ln lines_var)
  string(REGEX REPLACE "[^A-Za-z0-9]" "_" _id "${rel}")
  set(_id "${_id}_${fence_ln}")
  math(EXPR _first "${fence_ln} + 1")
  if(_kind STREQUAL "skip")
    math(EXPR _n_skip "${_n_skip} + 1")
    string(APPEND _snippets_text "\n// ${rel}:${fence_ln}: skipped (${_reason})\n")
  else()
    math(EXPR _n_${_kind} "${_n_${_kind}} + 1")
    set(_snippet "")
    set(_snippet_next "")
    set(_snip_includes "")
    foreach(_p IN LISTS _preludes)
      _emit_prelude(${_p})
    endforeach()
    _split_code(${lines_var} ${_first} "${file}")
    set(_preludes_note "")
    if(NOT _preludes STREQUAL "")
      string(REPLACE ";" "," _preludes_note " prelude=${_preludes}")
    endif()
    set(_ns "\n// ${rel}:${fence_ln} (${_kind}${_preludes_note})\n")
    string(APPEND _ns "namespace slosh_doc_snippets::${_id} {\n${_snippet}${_hoist}"
           "int snippet() {\n${_body}")
    if(_has_main)
      string(APPEND _ns "  return snippet_main();\n}\n")
    else()
      string(APPEND _ns "  return 0;\n}\n")
    endif()
    string(APPEND _ns "}  // namespace slosh_doc_snippets::${_id}\n")
    string(APPEND _snippets_text "${_ns}")
    # A snippet that writes #include lines claims to name its headers: it alone, with its
    # preludes, for the docs.snippets.alone.<id> checks.
    if(_own_includes)
      list(APPEND _alone_ids "${_id}")
      set(_alone_${_id} "${_snip_includes}")
      set(_alone_${_id}_text "${_ns}")
    endif()
    if(_kind STREQUAL "run")
      list(APPEND _run_ids "${_id}")
      string(APPEND _tests_text
             "TEST(DocSnippets, ${_id}) {\n"
             "  try {\n"
             "    EXPECT_EQ(slosh_doc_snippets::${_id}::snippet(), 0) << \"the snippet at ${rel}:${fence_ln}\";\n"
             "  } catch (const std::exception& e) {\n"
             "    ADD_FAILURE() << \"the snippet at ${rel}:${fence_ln} threw: \" << e.what();\n"
             "  }\n}\n")
    endif()
  endif()
endmacro()

# --- The Markdown files ------------------------------------------------------------------------
file(GLOB _docs RELATIVE "${SOURCE_DIR}" "${SOURCE_DIR}/docs/*.md")
list(SORT _docs)
set(_md_files README.md ${_docs})
set(_n_blocks 0)
foreach(_rel IN LISTS _md_files)
  set(_file "${SOURCE_DIR}/${_rel}")
  _read_lines("${_file}" _lines)
  set(_ln 0)
  set(_in_fence FALSE)
  set(_prev "")
  foreach(_l IN LISTS _lines)
    math(EXPR _ln "${_ln} + 1")
    if(_in_fence)
      if(_l MATCHES "^[ \t]*```[ \t]*$")
        set(_in_fence FALSE)
        if(_is_cpp)
          if(_marker_ok)
            _add_snippet("${_file}" "${_rel}" ${_fence_ln} _code)
          endif()
        endif()
      elseif(_is_cpp)
        string(LENGTH "${_indent}" _il)
        string(SUBSTRING "${_l}" 0 ${_il} _head)
        if(_head STREQUAL _indent)
          string(SUBSTRING "${_l}" ${_il} -1 _l)
        endif()
        list(APPEND _code "${_l}")
        # An empty line is an empty list element only when it is not the first one.
        if(_l STREQUAL "" AND _code STREQUAL "")
          set(_code "${_SC}EMPTY")
        endif()
      endif()
    elseif(_l MATCHES "^([ \t]*)```[ \t]*([A-Za-z0-9+_-]*)")
      set(_in_fence TRUE)
      set(_indent "${CMAKE_MATCH_1}")
      string(TOLOWER "${CMAKE_MATCH_2}" _lang)
      set(_is_cpp FALSE)
      if(_lang MATCHES "^(cpp|c\\+\\+|cxx)$")
        set(_is_cpp TRUE)
        math(EXPR _n_blocks "${_n_blocks} + 1")
        set(_fence_ln ${_ln})
        set(_code "")
        set(_marker_ok FALSE)
        if(_prev MATCHES "^[ \t]*<!--[ \t]*snippet:(.*)-->[ \t]*$")
          _parse_marker("${CMAKE_MATCH_1}")
          if(_marker_error STREQUAL "")
            set(_marker_ok TRUE)
          else()
            list(APPEND _errors "${_rel}:${_fence_ln}: ${_marker_error}")
          endif()
        else()
          list(APPEND _errors
               "${_rel}:${_fence_ln}: a ```${_lang} block without a marker: put <!-- snippet: run|compile [prelude=...] --> or <!-- snippet: skip reason=\"...\" --> on the line before the fence (docs/development.md, \"Code snippets in the docs\")")
        endif()
      endif()
    endif()
    set(_prev "${_l}")
  endforeach()
  if(_in_fence)
    list(APPEND _errors "${_rel}: a code fence is not closed")
  endif()
endforeach()

set(_summary "${_n_blocks} C++ blocks in README.md and docs/*.md: ${_n_run} run, ${_n_compile} compile, ${_n_skip} skip")
list(LENGTH _errors _n_errors)
if(_n_errors GREATER 0)
  string(REPLACE ";" "\n  " _msg "${_errors}")
  string(REPLACE "${_SC}" ";" _msg "${_msg}")
  string(REPLACE "${_LB}" "[" _msg "${_msg}")
  string(REPLACE "${_RB}" "]" _msg "${_msg}")
  string(REPLACE "${_BS}" "\\" _msg "${_msg}")
  if(MODE STREQUAL "check")
    message(FATAL_ERROR "docs snippets: ${_n_errors} error(s):\n  ${_msg}\n${_summary}")
  endif()
  message(WARNING "docs snippets: ${_n_errors} error(s) (ctest docs.snippets.markers fails):\n  ${_msg}")
endif()
message(STATUS "docs snippets: ${_summary}")
if(MODE STREQUAL "check")
  return()
endif()

# --- The generated translation unit -----------------------------------------------------------
set(_out "// Generated from README.md and docs/*.md by tests/docs/extract_snippets.cmake: do not edit.\n")
string(APPEND _out "// ${_summary}.\n#include <gtest/gtest.h>\n\n")
foreach(_inc IN LISTS _includes)
  string(APPEND _out "${_inc}\n")
endforeach()
string(APPEND _out
       "\n// Fragments declare what they show and may leave it unused; every other warning stays an error.\n"
       "#if defined(__clang__)\n#pragma clang diagnostic ignored \"-Wunknown-warning-option\"\n#endif\n"
       "#pragma GCC diagnostic ignored \"-Wunused-variable\"\n"
       "#pragma GCC diagnostic ignored \"-Wunused-but-set-variable\"\n"
       "#pragma GCC diagnostic ignored \"-Wunused-parameter\"\n"
       "#pragma GCC diagnostic ignored \"-Wunused-local-typedefs\"\n"
       "${_snippets_text}\n")
# Back to this file's own line numbers for the test cases.
string(REGEX MATCHALL "\n" _newlines "${_out}")
list(LENGTH _newlines _n_lines)
math(EXPR _n_lines "${_n_lines} + 2")
string(APPEND _out "#line ${_n_lines} \"${OUTPUT}\"\n${_tests_text}")
# Writes <text> (placeholders restored) to <path> when its content changes.
function(_write_if_changed path text)
  string(REPLACE "${_SC}EMPTY" "" text "${text}")
  string(REPLACE "${_SC}" ";" text "${text}")
  string(REPLACE "${_LB}" "[" text "${text}")
  string(REPLACE "${_RB}" "]" text "${text}")
  string(REPLACE "${_BS}" "\\" text "${text}")
  file(WRITE "${path}.tmp" "${text}")
  file(COPY_FILE "${path}.tmp" "${path}" ONLY_IF_DIFFERENT)
  file(REMOVE "${path}.tmp")
endfunction()
_write_if_changed("${OUTPUT}" "${_out}")

# One file per snippet that writes its own #include lines: its includes and its preludes'
# only, so an include it forgets is not hidden by another snippet's.
get_filename_component(_alone_dir "${OUTPUT}" DIRECTORY)
set(_alone_dir "${_alone_dir}/alone")
file(MAKE_DIRECTORY "${_alone_dir}")
foreach(_id IN LISTS _alone_ids)
  set(_a "// Generated by tests/docs/extract_snippets.cmake: one snippet alone, do not edit.\n")
  foreach(_inc IN LISTS _alone_${_id})
    string(APPEND _a "${_inc}\n")
  endforeach()
  string(APPEND _a "#if defined(__clang__)\n#pragma clang diagnostic ignored \"-Wunknown-warning-option\"\n#endif\n"
         "#pragma GCC diagnostic ignored \"-Wunused-variable\"\n"
         "#pragma GCC diagnostic ignored \"-Wunused-but-set-variable\"\n"
         "#pragma GCC diagnostic ignored \"-Wunused-parameter\"\n"
         "#pragma GCC diagnostic ignored \"-Wunused-local-typedefs\"\n"
         "${_alone_${_id}_text}")
  _write_if_changed("${_alone_dir}/${_id}.cpp" "${_a}")
endforeach()
_write_if_changed("${LIST_FILE}"
  "# Generated by tests/docs/extract_snippets.cmake.\nset(SLOSH_DOC_SNIPPETS_RUN ${_run_ids})\nset(SLOSH_DOC_SNIPPETS_ALONE ${_alone_ids})\n")
