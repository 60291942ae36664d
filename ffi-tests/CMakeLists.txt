# C11 tests of the C ABI, one executable per test_*.c, test_version against the static library;
# C++17 tests, one per test_*.cpp: test_pose_cxx (the C header from C++) and test_cxx_api (the
# C++ API of graspmc.hpp). GRASPMC_SANITIZE builds them with ASan + UBSan; GRASPMC_VALGRIND runs
# each under valgrind memcheck, where a definite leak fails (and test_handle_cycles once more
# without it, for its resident-memory bounds).
file(GLOB _c_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.c")
file(GLOB _cxx_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp")
find_package(Threads REQUIRED)

set(_warnings -Wall -Wextra -Wpedantic -Werror)
set(_sanitize_flags)
if(GRASPMC_SANITIZE)
  set(_sanitize_flags -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
endif()

find_program(VALGRIND_PROGRAM valgrind)
if(GRASPMC_VALGRIND AND NOT VALGRIND_PROGRAM)
  message(FATAL_ERROR "GRASPMC_VALGRIND=ON but valgrind was not found")
endif()

function(graspmc_add_ffi_test name source library)
  add_executable(${name} ${source})
  target_compile_options(${name} PRIVATE ${_warnings} ${_sanitize_flags})
  target_link_options(${name} PRIVATE ${_sanitize_flags})
  target_link_libraries(${name} PRIVATE ${library} m)
  # GMC_HOSTILE_DATA: the hostile-file corpus shared with the Rust tests; GMC_SHARED_DATA: the
  # real grippers and objects beside the repository; GMC_TEST_SCRATCH: a folder for the files a
  # test generates (each test names its own).
  target_compile_definitions(${name} PRIVATE GMC_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
                                             GMC_HOSTILE_DATA="${PROJECT_SOURCE_DIR}/tests/data/hostile"
                                             GMC_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
                                             GMC_TEST_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}")
  if(GRASPMC_VALGRIND)
    add_test(NAME ${name}
             COMMAND ${VALGRIND_PROGRAM} --error-exitcode=1 --leak-check=full
                     --errors-for-leak-kinds=definite,indirect $<TARGET_FILE:${name}>)
    # Tests with long loops (test_concurrency) shrink them under valgrind.
    set_tests_properties(${name} PROPERTIES ENVIRONMENT GMC_TEST_UNDER_VALGRIND=1)
  else()
    add_test(NAME ${name} COMMAND ${name})
  endif()
endfunction()

foreach(_source IN LISTS _c_tests)
  get_filename_component(_name "${_source}" NAME_WE)
  if(_name STREQUAL "test_version")
    graspmc_add_ffi_test(${_name} "${_source}" GraspMC::graspmc_static)
  else()
    graspmc_add_ffi_test(${_name} "${_source}" GraspMC::graspmc)
  endif()
  set_target_properties(${_name} PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
endforeach()

if(GRASPMC_VALGRIND)
  # The resident-memory bounds of test_handle_cycles hold without instrumentation only: this
  # build's binaries are uninstrumented, so run it once more directly.
  add_test(NAME test_handle_cycles_rss COMMAND test_handle_cycles)
endif()

foreach(_source IN LISTS _cxx_tests)
  get_filename_component(_name "${_source}" NAME_WE)
  graspmc_add_ffi_test(${_name} "${_source}" GraspMC::graspmc)
  target_link_libraries(${_name} PRIVATE Threads::Threads)
  set_target_properties(${_name} PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
endforeach()

if(GRASPMC_SANITIZE)
  # The tests really are instrumented (rustls-ffi's check).
  add_test(NAME asan_instrumented
           COMMAND sh -c "nm '$<TARGET_FILE:test_pose>' | grep -q __asan_init")
endif()
