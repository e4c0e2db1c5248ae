# A C++ program built against an installed hfx with find_package (tests/install/install_test.sh).
cmake_minimum_required(VERSION 3.25)
project(hfx_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(hfx 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE hfx::core hfx::color)
target_compile_definitions(consumer PRIVATE HFX_DATA_DIR_EXPECTED="${hfx_DATA_DIR}")
# Link every exported target once, so a broken one fails the test.
add_executable(link_all link_all.cpp)
target_link_libraries(link_all PRIVATE hfx::core hfx::color hfx::povray hfx::vdb hfx::mesh hfx::capi)
