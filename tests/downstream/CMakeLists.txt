# A minimal consumer of an installed ccr, used by the downstream_find_package test.
cmake_minimum_required(VERSION 3.20)
project(ccr_downstream LANGUAGES CXX)

find_package(ccr REQUIRED)
message(STATUS "ccr_DIR: ${ccr_DIR}")
message(STATUS "ccr_VERSION: ${ccr_VERSION}")

add_executable(app main.cpp)
target_link_libraries(app PRIVATE ccr::ccr)
