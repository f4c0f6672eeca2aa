# Runs one command and checks its exit code and output (stdout + stderr).
#   cmake -DCOMMAND="pgff|eval|ate|..." -DEXPECT_CODE=0 [-DEXPECT_REGEX1=...] [-DEXPECT_REGEX2=...]
#         [-DWORKDIR=...] -P check_command.cmake
string(REPLACE "|" ";" command "${COMMAND}")
if(NOT WORKDIR)
  set(WORKDIR ${CMAKE_CURRENT_BINARY_DIR})
endif()
execute_process(COMMAND ${command} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err
                WORKING_DIRECTORY ${WORKDIR})
set(all "${out}${err}")
if(NOT "${code}" STREQUAL "${EXPECT_CODE}")
  message(FATAL_ERROR "exit code ${code}, expected ${EXPECT_CODE}\n--- output ---\n${all}")
endif()
foreach(regex_var EXPECT_REGEX1 EXPECT_REGEX2 EXPECT_REGEX3 EXPECT_REGEX4)
  if(DEFINED ${regex_var} AND NOT "${all}" MATCHES "${${regex_var}}")
    message(FATAL_ERROR "output does not match '${${regex_var}}'\n--- output ---\n${all}")
  endif()
endforeach()
message(STATUS "ok (exit ${code})\n${all}")
