cmake_minimum_required(VERSION 3.16)
project(asc_fish LANGUAGES CXX)

# A plain `catkin_make` must give an optimised build: training speed depends on it.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-Wall -Wextra -Werror)
# The compensator's small networks (Eigen, float) run about 2x faster with AVX2 + FMA than with the
# x86-64 baseline (SSE2); see docs/sac.md. Enabled only when the building machine has both, so a
# binary never meets an instruction its CPU lacks. Every target gets the same flags, which Eigen's
# fixed-size types need for one memory layout across the program.
option(ASC_FISH_AVX2 "Compile with -mavx2 -mfma when the build machine supports them" ON)
# Opt-in: everything the build machine's CPU has (-march=native, as RLtools builds), AVX-512 on
# this machine's EPYC, whose 512-bit FMAs run at full width: the SAC step's products get twice the
# FLOPs per instruction (docs/sac.md). Off by default because the binary then runs only on CPUs
# with the same extensions, and a package built against asc_fish inherits the flags.
option(ASC_FISH_NATIVE "Compile with -march=native (the build machine's instruction set, AVX-512 where it has it)" OFF)
set(ASC_FISH_ARCH_FLAGS "")
if(ASC_FISH_NATIVE)
  # GCC 12 raises false -W(maybe-)uninitialized errors inside its own AVX-512 intrinsics headers
  # (the _mm512_undefined_* placeholders Eigen's packet functions pass), which -Werror would turn
  # into a failed build; the default build keeps both warnings as errors for our code.
  set(ASC_FISH_ARCH_FLAGS -march=native -Wno-uninitialized -Wno-maybe-uninitialized)
elseif(ASC_FISH_AVX2 AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  include(CheckCXXSourceRuns)
  set(CMAKE_REQUIRED_FLAGS "-mavx2 -mfma")
  check_cxx_source_runs("int main() { __builtin_cpu_init(); return (__builtin_cpu_supports(\"avx2\") && __builtin_cpu_supports(\"fma\")) ? 0 : 1; }" ASC_FISH_HAVE_AVX2_FMA)
  unset(CMAKE_REQUIRED_FLAGS)
  if(ASC_FISH_HAVE_AVX2_FMA)
    set(ASC_FISH_ARCH_FLAGS -mavx2 -mfma)
  endif()
endif()
add_compile_options(${ASC_FISH_ARCH_FLAGS})
# Exported to packages that build against asc_fish (cmake/asc_fish-extras.cmake.in).
string(REPLACE ";" " " ASC_FISH_ARCH_FLAGS_EXPORT "${ASC_FISH_ARCH_FLAGS}")

# ASC_FISH_CORE_ONLY builds the ROS-free core, its tests and benchmarks with plain CMake:
#   cmake -S . -B build -DASC_FISH_CORE_ONLY=ON && cmake --build build && ctest --test-dir build
option(ASC_FISH_CORE_ONLY "Build only the ROS-free core library, its tests and benchmarks" OFF)
# ASC_FISH_SANITIZE instruments the core and its tests (docs/testing.md; bin/run_sanitized builds it
# in its own directory): ON means address,undefined, or give GCC's list (e.g. "address" or
# "undefined"). Core-only, because MuJoCo's and ROS's libraries are not instrumented: a ROS node
# would mix instrumented and plain code and report false findings.
set(ASC_FISH_SANITIZE "" CACHE STRING "Sanitizers for the core build (ON = address,undefined); needs ASC_FISH_CORE_ONLY")
if(ASC_FISH_SANITIZE)
  if(NOT ASC_FISH_CORE_ONLY)
    message(FATAL_ERROR "ASC_FISH_SANITIZE needs -DASC_FISH_CORE_ONLY=ON (ROS's libraries are not instrumented)")
  endif()
  if(ASC_FISH_SANITIZE STREQUAL "ON")
    set(ASC_FISH_SANITIZE "address,undefined")
  endif()
  # -fno-sanitize-recover: an undefined-behaviour finding fails the test instead of scrolling past.
  add_compile_options(-fsanitize=${ASC_FISH_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${ASC_FISH_SANITIZE})
  # GCC 12 with -fsanitize raises a false -Wmaybe-uninitialized inside libstdc++'s <regex>
  # (std::function in _NFA::_M_insert_subexpr_*; GCC's manual warns that sanitizers can cause
  # false warnings), which -Werror would make fatal: off for the files that use std::regex only.
  set_source_files_properties(src/core/util/launch_args.cpp src/core/sim/world_params.cpp
    test/core/sim/fish_sim_test.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()

find_package(Eigen3 REQUIRED)
find_package(mujoco REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
# System identification's optimiser (Debian: libnlopt-dev).
find_package(NLopt REQUIRED)

# ---------------------------------------------------------------- ROS-free core
# One concept per file under src/core/<concept>/ (docs/architecture.md); the library is everything there.
file(GLOB_RECURSE ASC_FISH_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/core/*.cpp)
# The MPI candidate split is its own library, built only where MPI is found (train_asc under mpirun).
list(FILTER ASC_FISH_CORE_SOURCES EXCLUDE REGEX "/mpi_evaluator\\.cpp$")
add_library(asc_fish_core ${ASC_FISH_CORE_SOURCES})
target_include_directories(asc_fish_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(asc_fish_core PUBLIC Eigen3::Eigen mujoco::mujoco yaml-cpp Threads::Threads)
# No core header includes nlopt.h: users of the core link it, they need not compile against it.
target_link_libraries(asc_fish_core PRIVATE NLopt::nlopt)
target_compile_definitions(asc_fish_core PUBLIC
  ASC_FISH_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# Core tests: one GoogleTest binary per test/core/<concept>/<name>_test.cpp, no roscore needed.
file(GLOB_RECURSE ASC_FISH_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/core/*_test.cpp)
# Test support (the pendulum SAC and DDPG must solve before they touch the fish): for tests and
# benchmarks only, never part of the library.
file(GLOB ASC_FISH_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/support/*.cpp)
add_library(asc_fish_test_support STATIC ${ASC_FISH_TEST_SUPPORT})
target_include_directories(asc_fish_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/test)
target_link_libraries(asc_fish_test_support PUBLIC asc_fish_core)
# Core benchmarks: one Google Benchmark binary per bench/<name>_bench.cpp.
file(GLOB ASC_FISH_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*_bench.cpp)
find_package(benchmark QUIET)

# ES over MPI (Debian: libopenmpi-dev, openmpi-bin): `mpirun -np N train_asc ...`.
find_package(MPI QUIET COMPONENTS CXX)
if(MPI_CXX_FOUND)
  add_library(asc_fish_mpi STATIC ${CMAKE_CURRENT_SOURCE_DIR}/src/core/training/mpi_evaluator.cpp)
  target_link_libraries(asc_fish_mpi PUBLIC asc_fish_core MPI::MPI_CXX)
  target_compile_definitions(asc_fish_mpi PUBLIC ASC_FISH_HAVE_MPI=1)
  set(ASC_FISH_MPIEXEC "${MPIEXEC_EXECUTABLE}")
else()
  message(STATUS "asc_fish: MPI not found, train_asc is built without mpirun support")
  set(ASC_FISH_MPIEXEC "")
endif()

set(ASC_FISH_TOOL_TARGETS "")
# Tools: ROS-free command-line programs (src/tools/<tool>.cpp) linked against the core.
file(GLOB ASC_FISH_TOOLS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/tools/*.cpp)
foreach(tool_src ${ASC_FISH_TOOLS})
  get_filename_component(tool_name ${tool_src} NAME_WE)
  add_executable(${tool_name} ${tool_src})
  target_link_libraries(${tool_name} asc_fish_core)
  list(APPEND ASC_FISH_TOOL_TARGETS ${tool_name})
endforeach()
if(TARGET asc_fish_mpi)
  target_link_libraries(train_asc asc_fish_mpi)
endif()
# Tests that run train_asc (under mpirun when MPI is found) are told where both are.
set(ASC_FISH_TEST_DEFINITIONS ASC_FISH_TRAIN_ASC="$<TARGET_FILE:train_asc>" ASC_FISH_MPIEXEC="${ASC_FISH_MPIEXEC}")
# render_episode draws offscreen through OSMesa (no display) and writes PNG with zlib: only it links them.
if(TARGET render_episode)
  find_library(OSMESA_LIBRARY OSMesa)
  find_package(ZLIB REQUIRED)
  if(NOT OSMESA_LIBRARY)
    message(FATAL_ERROR "render_episode needs OSMesa (Debian: libosmesa6-dev)")
  endif()
  target_link_libraries(render_episode ${OSMESA_LIBRARY} ZLIB::ZLIB)
endif()

if(ASC_FISH_CORE_ONLY)
  enable_testing()
  find_package(GTest REQUIRED)
  foreach(test_src ${ASC_FISH_CORE_TESTS})
    get_filename_component(test_name ${test_src} NAME_WE)
    add_executable(${test_name} ${test_src})
    target_link_libraries(${test_name} asc_fish_core asc_fish_test_support GTest::gtest GTest::gtest_main GTest::gmock)
    target_compile_definitions(${test_name} PRIVATE ${ASC_FISH_TEST_DEFINITIONS})
    if(test_name STREQUAL "mpi_evaluator_test")
      add_dependencies(${test_name} train_asc)
      if(TARGET asc_fish_mpi)
        target_link_libraries(${test_name} asc_fish_mpi)
      endif()
    endif()
    add_test(NAME ${test_name} COMMAND ${test_name})
  endforeach()
  # An instrumented benchmark measures the sanitizer, not the code.
  if(benchmark_FOUND AND NOT ASC_FISH_SANITIZE)
    foreach(bench_src ${ASC_FISH_BENCHES})
      get_filename_component(bench_name ${bench_src} NAME_WE)
      add_executable(${bench_name} ${bench_src})
      target_link_libraries(${bench_name} asc_fish_core asc_fish_test_support benchmark::benchmark)
    endforeach()
  endif()
  return()
endif()

# ---------------------------------------------------------------- ROS layer
find_package(catkin REQUIRED COMPONENTS
  roscpp std_msgs std_srvs sensor_msgs nav_msgs geometry_msgs diagnostic_msgs
  visualization_msgs rosgraph_msgs tf2 tf2_ros rosbag message_generation)

file(GLOB ASC_FISH_MSGS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/msg CONFIGURE_DEPENDS msg/*.msg)
file(GLOB ASC_FISH_SRVS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/srv CONFIGURE_DEPENDS srv/*.srv)
add_message_files(FILES ${ASC_FISH_MSGS})
add_service_files(FILES ${ASC_FISH_SRVS})
generate_messages(DEPENDENCIES std_msgs geometry_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES asc_fish_core asc_fish_ros
  CFG_EXTRAS asc_fish-extras.cmake
  CATKIN_DEPENDS roscpp std_msgs std_srvs sensor_msgs nav_msgs geometry_msgs diagnostic_msgs
                 visualization_msgs rosgraph_msgs tf2 tf2_ros rosbag message_runtime)

# The tools were defined before catkin_package(), so they would land in build/: put them next to the nodes.
if(ASC_FISH_TOOL_TARGETS)
  set_target_properties(${ASC_FISH_TOOL_TARGETS} PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
endif()

# Node classes: parameters in, topics out; all computation is in asc_fish_core.
file(GLOB ASC_FISH_ROS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/ros/*.cpp)
add_library(asc_fish_ros ${ASC_FISH_ROS_SOURCES})
target_include_directories(asc_fish_ros PUBLIC include ${catkin_INCLUDE_DIRS})
target_link_libraries(asc_fish_ros PUBLIC asc_fish_core ${catkin_LIBRARIES})
add_dependencies(asc_fish_ros ${PROJECT_NAME}_generate_messages_cpp ${catkin_EXPORTED_TARGETS})

# One executable per src/nodes/<node>.cpp, named after the node.
file(GLOB ASC_FISH_NODES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/nodes/*.cpp)
set(ASC_FISH_NODE_TARGETS "")
foreach(node_src ${ASC_FISH_NODES})
  get_filename_component(node_name ${node_src} NAME_WE)
  add_executable(${node_name} ${node_src})
  target_link_libraries(${node_name} asc_fish_ros)
  list(APPEND ASC_FISH_NODE_TARGETS ${node_name})
endforeach()

if(benchmark_FOUND)
  foreach(bench_src ${ASC_FISH_BENCHES})
    get_filename_component(bench_name ${bench_src} NAME_WE)
    add_executable(${bench_name} ${bench_src})
    target_link_libraries(${bench_name} asc_fish_ros asc_fish_test_support benchmark::benchmark)
  endforeach()
endif()

# ---------------------------------------------------------------- tests
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  foreach(test_src ${ASC_FISH_CORE_TESTS})
    get_filename_component(test_name ${test_src} NAME_WE)
    catkin_add_gtest(${test_name} ${test_src} WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    # catkin_add_gtest links gtest without a main; the core tests use gmock's main, as in the
    # core-only build.
    target_link_libraries(${test_name} asc_fish_core asc_fish_test_support gmock_main gmock gtest)
    target_compile_definitions(${test_name} PRIVATE ${ASC_FISH_TEST_DEFINITIONS})
    if(test_name STREQUAL "mpi_evaluator_test")
      add_dependencies(${test_name} train_asc)
      if(TARGET asc_fish_mpi)
        target_link_libraries(${test_name} asc_fish_mpi)
      endif()
    endif()
  endforeach()
  # A rostest is test/ros/<name>.test; when test/ros/<name>.cpp exists it is the gtest it runs.
  file(GLOB ASC_FISH_ROSTESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/*.test)
  foreach(rostest_file ${ASC_FISH_ROSTESTS})
    get_filename_component(rt_name ${rostest_file} NAME_WE)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/${rt_name}.cpp)
      add_rostest_gtest(${rt_name} test/ros/${rt_name}.test test/ros/${rt_name}.cpp)
      target_link_libraries(${rt_name} asc_fish_ros)
      add_dependencies(${rt_name} ${ASC_FISH_NODE_TARGETS} ${ASC_FISH_TOOL_TARGETS})
    else()
      add_rostest(test/ros/${rt_name}.test DEPENDENCIES ${ASC_FISH_NODE_TARGETS} ${ASC_FISH_TOOL_TARGETS})
    endif()
  endforeach()
endif()

# ---------------------------------------------------------------- install
install(TARGETS asc_fish_core asc_fish_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
if(ASC_FISH_NODE_TARGETS OR ASC_FISH_TOOL_TARGETS)
  install(TARGETS ${ASC_FISH_NODE_TARGETS} ${ASC_FISH_TOOL_TARGETS} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()
install(DIRECTORY include/asc_fish/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY launch models config rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# scripts/ holds the Python ROS scripts (analysis); bin/ holds the shell entry points.
file(GLOB ASC_FISH_SCRIPTS ${CMAKE_CURRENT_SOURCE_DIR}/scripts/*)
if(ASC_FISH_SCRIPTS)
  catkin_install_python(PROGRAMS ${ASC_FISH_SCRIPTS} DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()
