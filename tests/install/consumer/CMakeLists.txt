# A CMake project outside RAC that finds the installed RAC and links its libraries: what a
# user of find_package(rac) writes (tests/install/test_install.sh builds it against the
# package unpacked in a scratch root).
cmake_minimum_required(VERSION 3.25)
project(rac_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(rac 0.1 REQUIRED)
add_executable(rac_consumer main.cpp)
target_link_libraries(rac_consumer PRIVATE rac::rac_nnc rac::rac_io_val)
