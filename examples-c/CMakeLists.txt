# Example programs that use an installed graspmc, as a user's own project would:
#
#   cmake -S examples-c -B build-examples -DCMAKE_PREFIX_PATH=/where/graspmc/is/installed
#   cmake --build build-examples && ./build-examples/map_grasp
cmake_minimum_required(VERSION 3.22)
project(graspmc_examples LANGUAGES C)

find_package(GraspMC 0.1 CONFIG REQUIRED)

add_executable(map_grasp map_grasp.c)
set_target_properties(map_grasp PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_compile_options(map_grasp PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(map_grasp PRIVATE GraspMC::graspmc)
