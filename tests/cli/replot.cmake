# Runs a scene (figures, no frames) into WORK/run, redraws its figures with `vipro plot WORK/run
# --out WORK/plot`, and requires the redrawn FILES byte-identical to the run's.
include(${CMAKE_CURRENT_LIST_DIR}/common.cmake)
string(REPLACE "|" ";" files "${FILES}")
file(REMOVE_RECURSE "${WORK}")
run_vipro("the run" "${VIPRO}" run "${SCENE}" --set render.frames=false --set render.video=false
  "--set=render.figure_formats=[\"png\",\"svg\",\"pdf\"]" --out "${WORK}/run" --quiet)
run_vipro("vipro plot" "${VIPRO}" plot "${WORK}/run" --format png --format svg --format pdf --out "${WORK}/plot" --quiet)
foreach(f IN LISTS files)
  same_file("${WORK}/run/${f}" "${WORK}/plot/${f}" "the redrawn ${f}")
endforeach()
