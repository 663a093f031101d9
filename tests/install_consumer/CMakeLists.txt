# A tiny project that uses an installed fba through find_package (issue 2).
cmake_minimum_required(VERSION 3.20)
project(fba_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(fba REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE fba::codec fba::core fba::player)
