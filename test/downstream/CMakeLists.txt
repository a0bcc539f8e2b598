# A program of another package that links asc_fish's core with its own (default) compiler flags,
# as a user's package would: find_package(catkin COMPONENTS asc_fish). Built by
# test/ros/downstream_build_test.py against the devel space.
cmake_minimum_required(VERSION 3.16)
project(asc_fish_downstream CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(catkin REQUIRED COMPONENTS asc_fish)
include_directories(${catkin_INCLUDE_DIRS})
# The pendulum is test support of asc_fish, not part of its library: the program compiles it itself.
add_executable(downstream_pendulum downstream_pendulum.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../support/pendulum.cpp)
target_include_directories(downstream_pendulum PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(downstream_pendulum ${catkin_LIBRARIES})
