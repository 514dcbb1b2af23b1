# Writes one ctest test per GoogleTest suite of a test binary (run after each
# build of it): `cmake -D EXE=... -D PREFIX=... -D OUT=... -D TIMEOUT=... -P suites_as_tests.cmake`.
# A suite runs in one process, so its fixture (a server, a GL context) starts
# once, not once per test: ./test's ctest steps went from 202 to 106 s under
# ASan and from 84 to 41 s in release (two at a time).
# A test that skips (GTEST_SKIP: a sample package missing) leaves its suite
# passed; its output says "[  SKIPPED ]".
cmake_minimum_required(VERSION 3.25)
foreach(var EXE PREFIX OUT TIMEOUT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "suites_as_tests.cmake: -D ${var}=... is missing")
  endif()
endforeach()

execute_process(COMMAND "${EXE}" --gtest_list_tests
                OUTPUT_VARIABLE listing ERROR_VARIABLE errors RESULT_VARIABLE status TIMEOUT 60)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "suites_as_tests.cmake: ${EXE} --gtest_list_tests failed (${status}): ${errors}")
endif()

# Only the unindented lines name suites; the indented test lines (and their
# "# GetParam() = ..." comments, which may hold brackets or ';') go first, and
# what is left is escaped before it becomes a CMake list.
string(REGEX REPLACE "\n[ \t][^\n]*" "" suiteLines "\n${listing}")
string(REPLACE "[" "_OPEN_BRACKET_" suiteLines "${suiteLines}")
string(REPLACE "]" "_CLOSE_BRACKET_" suiteLines "${suiteLines}")
string(REPLACE ";" "_SEMICOLON_" suiteLines "${suiteLines}")
string(REPLACE "\n" ";" lines "${suiteLines}")
set(script "# Written by suites_as_tests.cmake from ${EXE} --gtest_list_tests.\n")
set(count 0)
foreach(line IN LISTS lines)
  if(line STREQUAL "" OR line MATCHES "^Running main\\(\\) from ")
    continue()
  endif()
  # A suite line ends in '.' (a typed or parameterised one may add "  # ...").
  if(NOT line MATCHES "^([A-Za-z_0-9/]+)\\.(  #.*)?$")
    # Silence here would leave a suite untested with ctest green.
    message(FATAL_ERROR "suites_as_tests.cmake: ${EXE} --gtest_list_tests printed a line that names no suite: ${line}")
  endif()
  set(suite "${CMAKE_MATCH_1}")
  if(suite MATCHES "(^|/)DISABLED_")
    continue()
  endif()
  string(APPEND script
    "add_test([=[${PREFIX}.${suite}]=] [==[${EXE}]==] [=[--gtest_filter=${suite}.*]=])\n"
    "set_tests_properties([=[${PREFIX}.${suite}]=] PROPERTIES TIMEOUT ${TIMEOUT})\n")
  math(EXPR count "${count} + 1")
endforeach()
if(count EQUAL 0)
  message(FATAL_ERROR "suites_as_tests.cmake: ${EXE} lists no test suite:\n${listing}")
endif()
file(WRITE "${OUT}" "${script}")
