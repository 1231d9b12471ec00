# Runs one program and checks both its exit status and its output, so that a test passes only when the
# program did what a user would see: ctest's PASS_REGULAR_EXPRESSION alone ignores the exit status.
#   cmake -DCOMMAND="prog|arg|..." -DSTATUS=<expected exit status> -DMATCH=<regex over stdout + stderr>
#         [-DFILE=<a file the run must have written>] -P run_expect.cmake
string(REPLACE "|" ";" command "${COMMAND}")
execute_process(COMMAND ${command} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(JOIN " " shown ${command})
if(NOT "${status}" STREQUAL "${STATUS}")
  message(FATAL_ERROR "${shown}\nexit status ${status}, expected ${STATUS}\n--- output ---\n${out}${err}")
endif()
if(NOT "${out}${err}" MATCHES "${MATCH}")
  message(FATAL_ERROR "${shown}\noutput does not match '${MATCH}'\n--- output ---\n${out}${err}")
endif()
if(DEFINED FILE AND NOT EXISTS "${FILE}")
  message(FATAL_ERROR "${shown}\ndid not write ${FILE}\n--- output ---\n${out}${err}")
endif()
message(STATUS "exit status ${status} and output as expected")
