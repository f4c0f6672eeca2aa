# Checks one file of examples/config against the binary (registered by tests/cli/example_configs.cmake).
#   cmake -DPGFF=build/pgff -DFILE=examples/config/hdl32.yaml [-DPRESET=hdl32] [-DDRIFT=ON -DWORKDIR=dir]
#         [-DUPDATE=ON] -P check_example_config.cmake
# Every file must load (`pgff config dump --config FILE` exits 0). With PRESET the file must be a block of
# '#' comment lines followed by exactly what `pgff config dump --preset PRESET` prints, and must read back
# to that same dump. DRIFT=ON checks the checker: it changes one value in a copy under WORKDIR and fails
# unless the copy is rejected. UPDATE=ON rewrites FILE: its comment block, then the current dump.
function(run_pgff out_var)
  execute_process(COMMAND ${PGFF} config dump ${ARGN} RESULT_VARIABLE code OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if(NOT code EQUAL 0)
    list(JOIN ARGN " " args)
    message(FATAL_ERROR "pgff config dump ${args}: exit code ${code}\n${out}${err}")
  endif()
  set(${out_var} "${out}" PARENT_SCOPE)
endfunction()

# Sets result_var to "" when `path` is current, else to what is wrong.
function(compare_with_dump path dump result_var)
  file(READ ${path} text)
  string(LENGTH "${text}" text_length)
  string(LENGTH "${dump}" dump_length)
  math(EXPR header_length "${text_length} - ${dump_length}")
  set(problem "")
  if(header_length LESS 0)
    set(problem "shorter than `pgff config dump --preset ${PRESET}`")
  else()
    string(SUBSTRING "${text}" 0 ${header_length} header)
    string(SUBSTRING "${text}" ${header_length} -1 tail)
    if(NOT tail STREQUAL dump)
      set(problem "does not end with the current `pgff config dump --preset ${PRESET}`")
    elseif(NOT header MATCHES "^(#[^\n]*\n)*$")
      set(problem "has lines other than '#' comments before the dump")
    else()
      run_pgff(reread --config ${path})
      if(NOT reread STREQUAL dump)
        set(problem "does not read back to the dump (`pgff config dump --config FILE` differs)")
      endif()
    endif()
  endif()
  set(${result_var} "${problem}" PARENT_SCOPE)
endfunction()

run_pgff(loaded --config ${FILE})
if(NOT PRESET)
  message(STATUS "ok: ${FILE} loads")
  return()
endif()
run_pgff(dump --preset ${PRESET})

if(UPDATE)
  file(READ ${FILE} text)
  string(REGEX MATCH "^(#[^\n]*\n)*" header "${text}")
  # The file's own block ends where the dump's first line ("# pgff <version> resolved ...") starts.
  string(FIND "\n${header}" "\n# pgff " dump_start)
  if(dump_start GREATER -1)
    string(SUBSTRING "${header}" 0 ${dump_start} header)
  endif()
  file(WRITE ${FILE} "${header}${dump}")
  message(STATUS "updated ${FILE}")
  return()
endif()

if(DRIFT)
  # A value a user would notice: num_rings 64 -> 164 (every sensor dump has the key).
  file(READ ${FILE} text)
  string(REGEX REPLACE "num_rings: ([0-9]+)" "num_rings: 1\\1" drifted "${text}")
  if(drifted STREQUAL text)
    message(FATAL_ERROR "${FILE}: no num_rings to change")
  endif()
  set(copy ${WORKDIR}/drifted_${PRESET}.yaml)
  file(WRITE ${copy} "${drifted}")
  compare_with_dump(${copy} "${dump}" problem)
  if(problem STREQUAL "")
    message(FATAL_ERROR "a drifted copy of ${FILE} (${copy}) passed the check")
  endif()
  message(STATUS "ok: the drifted copy is rejected: ${problem}")
  return()
endif()

compare_with_dump(${FILE} "${dump}" problem)
if(NOT problem STREQUAL "")
  message(FATAL_ERROR "${FILE} ${problem}. Regenerate it (the comment block is kept) with\n"
                      "  cmake -DPGFF=build/pgff -DFILE=${FILE} -DPRESET=${PRESET} -DUPDATE=ON -P "
                      "${CMAKE_CURRENT_LIST_FILE}")
endif()
message(STATUS "ok: ${FILE} is `pgff config dump --preset ${PRESET}`")
