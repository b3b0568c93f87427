# A project outside graspd that uses an installed copy through find_package (tests/cmake_consumer.sh).
cmake_minimum_required(VERSION 3.22)
project(graspd_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(graspd 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE graspd::core graspd::learning)
