# Example programs that use an installed graspmc, as a user's own project would:
#
#   cmake -S examples-c -B build-examples -DCMAKE_PREFIX_PATH=/where/graspmc/is/installed
#   cmake --build build-examples && ./build-examples/map_grasp && ./build-examples/learn_grasps
#
# dart_evaluator is built only when DART is found (GRASPMC_REQUIRE_DART=ON to insist).
#
# The Bullet contact evaluator (bullet_evaluator, bullet_agreement) is built when pkg-config
# finds Bullet (`bullet-float64`, Debian's libbullet-dev); -DGRASPMC_REQUIRE_BULLET=ON makes it
# required.
cmake_minimum_required(VERSION 3.22)
project(graspmc_examples LANGUAGES C CXX)

find_package(GraspMC 0.2 CONFIG REQUIRED)

# C: map a grasp into the world (graspmc.h).
add_executable(map_grasp map_grasp.c)
set_target_properties(map_grasp PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_compile_options(map_grasp PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(map_grasp PRIVATE GraspMC::graspmc)

# C: learn grasps of a bundled object with the bundled gripper (graspmc.h).
add_executable(learn_grasps learn_grasps.c)
set_target_properties(learn_grasps PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_compile_options(learn_grasps PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(learn_grasps PRIVATE GraspMC::graspmc)

# C: the learner over a quality function of the caller's own (graspmc.h).
add_executable(quality_callback quality_callback.c)
set_target_properties(quality_callback PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_compile_options(quality_callback PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(quality_callback PRIVATE GraspMC::graspmc m)

# C++17: evaluate grasps through a contact callback (graspmc.hpp).
add_executable(evaluate_grasp evaluate_grasp.cpp)
set_target_properties(evaluate_grasp PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_compile_options(evaluate_grasp PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(evaluate_grasp PRIVATE GraspMC::graspmc)

# C++17: a contact-callback evaluator on DART (graspmc.hpp; DART's URDF loader and its FCL
# collision detection close the gripper onto the object), compared with the built-in evaluator
# and run under the learner. Built when DART 6.12+ with its URDF component is found (Debian:
# libdart-dev libdart-utils-urdf-dev); -DGRASPMC_REQUIRE_DART=ON makes it an error otherwise.
option(GRASPMC_REQUIRE_DART "Fail when DART (with utils-urdf) is missing, instead of skipping dart_evaluator" OFF)
if(GRASPMC_REQUIRE_DART)
  find_package(DART 6.12 CONFIG REQUIRED COMPONENTS utils-urdf)
else()
  find_package(DART 6.12 CONFIG QUIET COMPONENTS utils-urdf)
endif()
if(DART_FOUND)
  add_executable(dart_evaluator dart_evaluator.cpp)
  set_target_properties(dart_evaluator PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
  target_compile_options(dart_evaluator PRIVATE -Wall -Wextra -Wpedantic)
  # Where the program finds its default gripper and object (examples-c/data).
  target_compile_definitions(dart_evaluator PRIVATE GRASPMC_EXAMPLE_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  target_link_libraries(dart_evaluator PRIVATE GraspMC::graspmc dart dart-utils-urdf)
else()
  message(STATUS "DART not found: dart_evaluator is not built (apt-get install libdart-dev libdart-utils-urdf-dev)")
endif()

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
