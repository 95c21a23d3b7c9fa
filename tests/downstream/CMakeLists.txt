# A minimal consumer of an installed ccr, used by the downstream_find_package test.
# CCR_DOWNSTREAM_IO=ON (the build had ccr_io): also requires and uses component io.
cmake_minimum_required(VERSION 3.20)
project(ccr_downstream LANGUAGES CXX)

option(CCR_DOWNSTREAM_IO "Require ccr's io component and run a scenario" OFF)
if(CCR_DOWNSTREAM_IO)
  find_package(ccr REQUIRED COMPONENTS io)
else()
  find_package(ccr REQUIRED)
endif()
message(STATUS "ccr_DIR: ${ccr_DIR}")
message(STATUS "ccr_VERSION: ${ccr_VERSION}")

add_executable(app main.cpp)
target_link_libraries(app PRIVATE ccr::ccr)
if(CCR_DOWNSTREAM_IO)
  target_link_libraries(app PRIVATE ccr::io)
  target_compile_definitions(app PRIVATE CCR_DOWNSTREAM_IO=1)
endif()
