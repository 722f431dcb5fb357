# A program of someone else's that uses the installed NEAT core:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/where/it/was/installed && cmake --build build
cmake_minimum_required(VERSION 3.25)
project(neat_consumer CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(neatpilot_neat REQUIRED)
add_executable(neat_consumer main.cpp)
target_link_libraries(neat_consumer PRIVATE neatpilot::np_neat)
