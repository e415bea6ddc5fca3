# Runs a scene (figures, no frames) into WORK/run, redraws its figures with `vipro plot WORK/run
# --out WORK/plot`, and requires the redrawn FILES byte-identical to the run's.
string(REPLACE "|" ";" files "${FILES}")
file(REMOVE_RECURSE "${WORK}")
execute_process(COMMAND "${VIPRO}" run "${SCENE}" --set render.frames=false --set render.video=false
  "--set=render.figure_formats=[\"png\",\"svg\",\"pdf\"]" --out "${WORK}/run" --quiet RESULT_VARIABLE rc_run)
execute_process(COMMAND "${VIPRO}" plot "${WORK}/run" --format png --format svg --format pdf --out "${WORK}/plot" --quiet
  RESULT_VARIABLE rc_plot ERROR_VARIABLE err)
if(NOT rc_run EQUAL 0 OR NOT rc_plot EQUAL 0)
  message(FATAL_ERROR "run exited ${rc_run}, plot ${rc_plot}: ${err}")
endif()
foreach(f IN LISTS files)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${WORK}/run/${f}" "${WORK}/plot/${f}" RESULT_VARIABLE diff)
  if(NOT diff EQUAL 0)
    message(FATAL_ERROR "${f}: the redrawn figure differs from the run's")
  endif()
endforeach()
