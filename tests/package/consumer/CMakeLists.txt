# A project outside vipro's tree that uses its installed CMake package, as a user's would.
cmake_minimum_required(VERSION 3.25)
project(vipro_consumer LANGUAGES CXX)
find_package(vipro 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE vipro::scene)
target_compile_features(consumer PRIVATE cxx_std_20)
