# Helpers for the CLI test scripts.

# run_vipro(<what> <command...>): runs the command, fails the test unless it exits 0
function(run_vipro what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} exited ${rc}\n${out}\n${err}")
  endif()
endfunction()

# same_file(<a> <b> <what>): fails the test unless the two files are byte-identical
function(same_file a b what)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${a}" "${b}" RESULT_VARIABLE diff)
  if(NOT diff EQUAL 0)
    message(FATAL_ERROR "${what}: ${b} differs from ${a}")
  endif()
endfunction()

# cut_copy(<from> <to> <divisor> <extra>): writes the first len/divisor + extra bytes of a file,
# which ends in the middle of a row: a file a killed run left behind
function(cut_copy from to divisor extra)
  file(READ "${from}" whole)
  string(LENGTH "${whole}" n)
  math(EXPR cut "${n} / ${divisor} + ${extra}")
  string(SUBSTRING "${whole}" 0 ${cut} part)
  file(WRITE "${to}" "${part}")
endfunction()
