# Regression: every scene in scenes/ gives the states.csv whose hash hashes.txt records and the
# metrics.json of metrics/<scene>.json (check_hashes.cmake). One test per scene, so a failure names it.
set_property(DIRECTORY PROPERTY LABELS regression)  # ctest -L regression
file(GLOB_RECURSE scene_files RELATIVE ${PROJECT_SOURCE_DIR} CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenes/*.toml)
list(SORT scene_files)
# scenes whose [expect] states a target today's code does not meet yet (pending.txt, one path a
# line, with what they measure): no regression test until they do; tools/regression-hashes.sh
# skips them too
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/pending.txt pending_lines REGEX "^scenes/")
foreach(line IN LISTS pending_lines)
  string(REGEX REPLACE "[ \t].*$" "" pending_scene "${line}")
  list(REMOVE_ITEM scene_files "${pending_scene}")
endforeach()
set(hashes ${CMAKE_CURRENT_SOURCE_DIR}/hashes.txt)
foreach(scene IN LISTS scene_files)
  string(MAKE_C_IDENTIFIER "${scene}" tag)
  string(REGEX REPLACE "^scenes/(.*)\\.toml$" "\\1" scene_stem "${scene}")
  add_test(NAME "regression: ${scene}"
    COMMAND ${CMAKE_COMMAND} -DVIPRO=$<TARGET_FILE:vipro> -DSOURCE=${PROJECT_SOURCE_DIR} -DSCENE=${scene}
      -DHASHES=${hashes} -DGOLDEN=${CMAKE_CURRENT_SOURCE_DIR}/metrics/${scene_stem}.json -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work/${tag}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/check_hashes.cmake)
endforeach()
foreach(long IN ITEMS scenes/examples/swarm-1000.toml scenes/navigation/circle-128.toml)
  if(TEST "regression: ${long}")
    set_property(TEST "regression: ${long}" APPEND PROPERTY LABELS slow)
  endif()
endforeach()
