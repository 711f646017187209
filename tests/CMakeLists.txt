find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per module: tests/<module>/*_test.cpp -> rameno_<module>_tests.
set(RAMENO_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

# Build time (the full build plus tests must stay well under 15 minutes on two cores): in
# RelWithDebInfo builds the test objects get -g1 (line tables and function names, so backtraces
# and gdb's `bt` still show function and file:line) instead of full -g; tracking the locations
# of the locals of the Eigen-heavy test bodies is about a quarter of their compile time. The
# libraries and the rameno executable keep the build type's full -g;
# -DRAMENO_TESTS_FULL_DEBUG_INFO=ON gives the tests full -g as well.
option(RAMENO_TESTS_FULL_DEBUG_INFO "Full -g for the test objects in RelWithDebInfo builds" OFF)
get_filename_component(RAMENO_SHARED_DATA_DIR ${PROJECT_SOURCE_DIR}/../shared/data ABSOLUTE)
foreach(module math model anatomy mocap ik eval io apps)
  file(GLOB test_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp)
  if(test_srcs)
    add_executable(rameno_${module}_tests ${test_srcs})
    if(TARGET rameno_${module})
      set(lib rameno_${module})
    else()
      set(lib rameno)
    endif()
    target_link_libraries(rameno_${module}_tests PRIVATE ${lib} GTest::gtest GTest::gmock GTest::gtest_main rameno_warnings)
    target_include_directories(rameno_${module}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(rameno_${module}_tests PRIVATE
      RAMENO_TEST_DATA_DIR="${RAMENO_TEST_DATA_DIR}"
      RAMENO_SHARED_DATA_DIR="${RAMENO_SHARED_DATA_DIR}"
      RAMENO_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
      RAMENO_CLI="$<$<TARGET_EXISTS:rameno_cli>:$<TARGET_FILE:rameno_cli>>")
    if(TARGET rameno_cli AND module STREQUAL "apps")
      add_dependencies(rameno_${module}_tests rameno_cli)
    endif()
    if(NOT RAMENO_TESTS_FULL_DEBUG_INFO)
      target_compile_options(rameno_${module}_tests PRIVATE $<$<CONFIG:RelWithDebInfo>:-g1>)
    endif()
    gtest_discover_tests(rameno_${module}_tests DISCOVERY_MODE PRE_TEST
                         WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  endif()
endforeach()

# find_package(rameno) works for a consumer: install into a scratch prefix, build tests/consumer.
add_test(NAME consumer.find_package
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${PROJECT_BINARY_DIR}
    -DWORK_DIR=${PROJECT_BINARY_DIR}/consumer-check
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check.cmake)
set_tests_properties(consumer.find_package PROPERTIES TIMEOUT 600)
