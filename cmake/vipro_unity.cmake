# The app preset (the README's first command) and the release preset compile each library in
# batches of sources (VIPRO_UNITY_LIBRARIES: CMAKE_UNITY_BUILD for src/ alone, 8 to a batch): a
# fresh machine's first build parses the standard library, toml++, CLI11, Eigen and Box2D once a
# batch instead of once a file. The release preset does it too so that CI builds the batches the
# README's first command builds (a name two files share breaks only a batched build); the tests,
# the benchmarks and the asan and fuzz presets compile file by file (a missing include that a
# batch hides still fails there). A batch is one translation unit, so two files of a library that define the same
# name in an anonymous namespace cannot share one; these compile alone (the compiler names the
# file when a new pair collides: rename one, or add it here).
set_source_files_properties(
  core/ring_kernel.cpp           # prefetch_ahead, as in second_order_ring.cpp
  scene/read_robot_tables.cpp    # big, as in read_sections.cpp and read_world.cpp
  layout/shape_limits.cpp        # format(), as in layout.cpp
  layout/free_starts.cpp         # max_pairwise, as in layout.cpp
  figure/frame.cpp               # a parameter pad, beside draw.cpp's constant pad (-Wshadow)
  io/graphml_writer.cpp          # append_integer(), as in writers.cpp
  app/sweep/summary.cpp          # Column, columns(), st, phys, as in record.cpp
  PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
# The analysis library compiles file by file: its sources are few and each heavy (Eigen), and 7 of
# them in one batch were the build's longest job by far (15 minutes on a loaded 2-core machine,
# longer than any two other batches together), one core working while the other waited; GCC 12 also warns on a vector's erase there (-Wstringop-overflow, a false
# positive) once the batch is inlined into radius_lifted.
set_target_properties(vipro_analysis PROPERTIES UNITY_BUILD OFF)
