# cmake --preset fuzz && cmake --build --preset fuzz && tools/fuzz.sh   (libFuzzer, clang)
add_executable(fuzz_scene fuzz_scene.cpp)
target_link_libraries(fuzz_scene PRIVATE vipro::scene vipro::options)
target_link_options(fuzz_scene PRIVATE -fsanitize=fuzzer)

add_executable(fuzz_map fuzz_map.cpp)
target_link_libraries(fuzz_map PRIVATE vipro::scene vipro::layout vipro::options)
target_link_options(fuzz_map PRIVATE -fsanitize=fuzzer)

add_executable(fuzz_font fuzz_font.cpp)
target_link_libraries(fuzz_font PRIVATE vipro::render vipro::options)
target_link_options(fuzz_font PRIVATE -fsanitize=fuzzer)
