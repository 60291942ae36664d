# Example programs that use an installed graspmc, as a user's own project would:
#
#   cmake -S examples-c -B build-examples -DCMAKE_PREFIX_PATH=/where/graspmc/is/installed
#   cmake --build build-examples && ./build-examples/map_grasp
#
# The Bullet contact evaluator (bullet_evaluator, bullet_agreement) is built when pkg-config
# finds Bullet (`bullet-float64`, Debian's libbullet-dev); -DGRASPMC_REQUIRE_BULLET=ON makes it
# required.
cmake_minimum_required(VERSION 3.22)
project(graspmc_examples LANGUAGES C CXX)

find_package(GraspMC 0.1 CONFIG REQUIRED)

add_executable(map_grasp map_grasp.c)
set_target_properties(map_grasp PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_compile_options(map_grasp PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(map_grasp PRIVATE GraspMC::graspmc)

option(GRASPMC_REQUIRE_BULLET "Fail when Bullet is missing instead of skipping the Bullet examples" OFF)
set(GRASPMC_BULLET_MODULE "bullet-float64" CACHE STRING
    "pkg-config module of Bullet: bullet-float64 (double precision) or bullet (single)")
set(GRASPMC_EXAMPLE_GRIPPER "${CMAKE_CURRENT_SOURCE_DIR}/../ffi-tests/data/box_gripper.urdf" CACHE FILEPATH
    "The box-finger gripper the Bullet examples use by default")

find_package(PkgConfig)
if(PkgConfig_FOUND)
  if(GRASPMC_REQUIRE_BULLET)
    pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET ${GRASPMC_BULLET_MODULE})
  else()
    pkg_check_modules(BULLET IMPORTED_TARGET ${GRASPMC_BULLET_MODULE})
  endif()
elseif(GRASPMC_REQUIRE_BULLET)
  message(FATAL_ERROR "pkg-config is needed to find Bullet")
endif()

if(BULLET_FOUND)
  foreach(program bullet_evaluator bullet_agreement)
    add_executable(${program} ${program}.cpp)
    set_target_properties(${program} PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
    target_compile_options(${program} PRIVATE -Wall -Wextra -Wpedantic)
    target_compile_definitions(${program} PRIVATE GMC_EXAMPLE_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
                                                  GMC_EXAMPLE_GRIPPER="${GRASPMC_EXAMPLE_GRIPPER}")
    target_link_libraries(${program} PRIVATE GraspMC::graspmc PkgConfig::BULLET)
  endforeach()
else()
  message(STATUS "Bullet (${GRASPMC_BULLET_MODULE}) not found: the Bullet examples are not built")
endif()
