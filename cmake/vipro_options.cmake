# Compile options every vipro target links through vipro_options (an INTERFACE target), never at
# directory scope.
add_library(vipro_options INTERFACE)
add_library(vipro::options ALIAS vipro_options)

# Bit-identical runs: no FMA contraction, no fast-math, on every compiler and -march.
target_compile_options(vipro_options INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off -fno-fast-math>)

# vipro's own warnings (and -Werror below) apply to vipro's build only: the installed package
# gives a user's project the determinism flags above and nothing of vipro's warning policy
# (tests/package builds such a project, with a warning in it, against the installed vipro)
target_compile_options(vipro_options INTERFACE
  $<BUILD_INTERFACE:$<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
     -Woverloaded-virtual -Wcast-align -Wimplicit-fallthrough>>)
# GCC 12's -Wrestrict reports overlapping memcpy in libstdc++'s operator+ on strings at -O3, a known
# false positive (GCC bug 105329); it finds nothing real in vipro
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(vipro_options INTERFACE $<BUILD_INTERFACE:-Wno-restrict>)
endif()
if(VIPRO_WARNINGS_AS_ERRORS)
  target_compile_options(vipro_options INTERFACE $<BUILD_INTERFACE:$<$<CXX_COMPILER_ID:GNU,Clang>:-Werror>>)
endif()
option(VIPRO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(VIPRO_SANITIZE)
  target_compile_options(vipro_options INTERFACE $<BUILD_INTERFACE:-O1 -fsanitize=address,undefined
    -fno-sanitize-recover=all -fno-omit-frame-pointer>)
  # a sanitized build's static libraries need the runtimes wherever they are linked
  target_link_options(vipro_options INTERFACE -fsanitize=address,undefined)
endif()
if(VIPRO_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "VIPRO_FUZZ needs clang (cmake --preset fuzz)")
  endif()
  # every library is instrumented for coverage; the fuzz target links libFuzzer's main
  target_compile_options(vipro_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -g)
  target_link_options(vipro_options INTERFACE -fsanitize=address,undefined)
endif()
if(VIPRO_NATIVE)
  target_compile_options(vipro_options INTERFACE -march=native)
endif()
