# Writes one ctest test per GoogleTest suite of a test binary (run after each
# build of it): `cmake -D EXE=... -D PREFIX=... -D OUT=... -D TIMEOUT=... -P suites_as_tests.cmake`.
# A suite runs in one process, so its fixture (a server, a GL context) starts
# once, not once per test: ./test's suites took 161 s instead of 394 s of
# one process per test under ASan, 46 s instead of 154 s in release.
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

string(REPLACE "\n" ";" lines "${listing}")
set(script "# Written by suites_as_tests.cmake from ${EXE} --gtest_list_tests.\n")
set(count 0)
foreach(line IN LISTS lines)
  # A suite line is unindented and ends in '.' (a typed or parameterised one may add "  # ...").
  if(line MATCHES "^([A-Za-z_0-9/]+)\\.( .*)?$")
    set(suite "${CMAKE_MATCH_1}")
    if(suite MATCHES "(^|/)DISABLED_")
      continue()
    endif()
    string(APPEND script
      "add_test([=[${PREFIX}.${suite}]=] [==[${EXE}]==] [=[--gtest_filter=${suite}.*]=])\n"
      "set_tests_properties([=[${PREFIX}.${suite}]=] PROPERTIES TIMEOUT ${TIMEOUT})\n")
    math(EXPR count "${count} + 1")
  endif()
endforeach()
if(count EQUAL 0)
  message(FATAL_ERROR "suites_as_tests.cmake: ${EXE} lists no test suite:\n${listing}")
endif()
file(WRITE "${OUT}" "${script}")
