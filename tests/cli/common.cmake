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

# refused_once(<what> <rc> <err> <pattern> <once> <path>): a refusal as the house has it: exit 2,
# stderr matching <pattern>, the message printed once (<once> matched exactly once), <path> not written
function(refused_once what rc err pattern once path)
  if(NOT rc EQUAL 2)
    message(FATAL_ERROR "${what} exited ${rc}, expected 2\n${err}")
  endif()
  if(NOT err MATCHES "${pattern}")
    message(FATAL_ERROR "${what}: stderr does not say what is refused (${pattern}):\n${err}")
  endif()
  string(REGEX MATCHALL "${once}" copies "${err}")
  list(LENGTH copies n)
  if(NOT n EQUAL 1)
    message(FATAL_ERROR "${what}: the refusal is printed ${n} times, expected once:\n${err}")
  endif()
  if(EXISTS "${path}")
    message(FATAL_ERROR "${what}: ${path} was written")
  endif()
endfunction()

# printed_once(<what> <pattern> <err>): <pattern> matches stderr exactly once (a message every rank
# or every retry would print again)
function(printed_once what pattern err)
  string(REGEX MATCHALL "${pattern}" copies "${err}")
  list(LENGTH copies n)
  if(NOT n EQUAL 1)
    message(FATAL_ERROR "${what}: the message is printed ${n} times, expected once:\n${err}")
  endif()
endfunction()

# only_output_beside(<what> <work>): <work> holds the output folder `out` and its lock, nothing
# else (no staging folder left by a run that failed or was interrupted)
function(only_output_beside what work)
  file(GLOB left RELATIVE "${work}" "${work}/*")
  list(REMOVE_ITEM left "out" ".out.lock")  # the folder's lock stays, as after every run
  if(left)
    message(FATAL_ERROR "${what}: beside the output folder: ${left}")
  endif()
endfunction()
