# The translation units built with AVX2 / AVX-512 flags (src/core/exchange/window_avx*.cpp) must define no
# global or weak function but their entry points: a shared inline function compiled with those flags
# could be picked by the linker for a caller on a processor without them.
# Inputs: OBJECTS (the core library's object files, ;-separated as '|'), NM, X86_ISAS (1 when core
# is built with the per-ISA units: then both must be found, so that a renamed unit cannot make
# this check pass by checking nothing).
string(REPLACE "|" ";" objects "${OBJECTS}")
set(checked 0)
foreach(obj IN LISTS objects)
  if(NOT obj MATCHES "window_avx(2|512)\\.cpp\\.o$")
    continue()
  endif()
  math(EXPR checked "${checked} + 1")
  execute_process(COMMAND "${NM}" --defined-only --extern-only -C "${obj}" OUTPUT_VARIABLE symbols RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "nm failed on ${obj}")
  endif()
  string(REPLACE "\n" ";" lines "${symbols}")
  foreach(line IN LISTS lines)
    # code only (T text, W weak, i indirect): data (a weak personality reference under ASan, say)
    # is the same on every processor
    if(line STREQUAL "" OR NOT line MATCHES "^[0-9a-f]* [TWi] " OR line MATCHES "window_(exchange|jitter)_avx(2|512)\\(")
      continue()
    endif()
    message(FATAL_ERROR "${obj} exports a symbol it must keep internal: ${line}")
  endforeach()
endforeach()
if(X86_ISAS AND NOT checked EQUAL 2)
  message(FATAL_ERROR "expected the two per-ISA units (window_avx2, window_avx512) among core's objects, found ${checked}")
endif()
if(checked EQUAL 0)
  message(STATUS "no per-ISA translation units in this build (not x86-64): nothing to check")
endif()
