find_package(GTest REQUIRED)  # found already by the top level (CMakeLists.txt)
include(GoogleTest)

# One test executable per module: tests/<module>/*_test.cpp -> rameno_<module>_tests.
# The test files are compiled in unity batches like the library (RAMENO_UNITY): one parse of
# GoogleTest, Eigen and the module's headers a batch. These files define file-local fixtures or
# helpers under a name another file of their module uses too (Fixture, kData, run, rad, …), and
# are compiled on their own instead; a new clash shows as a redefinition error in a unity build.
set(RAMENO_TESTS_OUTSIDE_UNITY
  anatomy/stiffness_test.cpp
  apps/experiment_test.cpp apps/labfiles_test.cpp apps/simulate_test.cpp apps/solve_limits_test.cpp
  apps/solve_solver_test.cpp apps/view_test.cpp
  ik/dls_test.cpp ik/fast_chain_test.cpp ik/jacobian_test.cpp
  io/bounded_resources_test.cpp io/fuzz_corpus_test.cpp io/hanim_errors_test.cpp io/hanim_test.cpp io/joint_description_test.cpp io/qualisys_tsv_test.cpp io/trc_test.cpp
  mocap/outliers_test.cpp mocap/probe_test.cpp model/skeleton_test.cpp report/bvh_export_test.cpp report/motion_x3d_test.cpp)
foreach(f ${RAMENO_TESTS_OUTSIDE_UNITY})
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/${f} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endforeach()
set(RAMENO_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

get_filename_component(RAMENO_SHARED_DATA_DIR ${PROJECT_SOURCE_DIR}/../shared/data ABSOLUTE)
foreach(module math model anatomy mocap sim ik eval io report pipeline apps)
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
    set_target_properties(rameno_${module}_tests PROPERTIES
                          UNITY_BUILD ${RAMENO_UNITY} UNITY_BUILD_BATCH_SIZE ${RAMENO_UNITY_BATCH})
    # The test files themselves at -O1 (the library they test keeps the build type's -O2): compiling
    # them is most of `make test`, and -O1 takes a quarter less (c3d_test.cpp: 10.5 s -> 8.1 s of CPU).
    target_compile_options(rameno_${module}_tests PRIVATE $<$<CONFIG:RelWithDebInfo,Release>:-O1>)
    target_compile_definitions(rameno_${module}_tests PRIVATE
      RAMENO_TEST_DATA_DIR="${RAMENO_TEST_DATA_DIR}"
      RAMENO_SHARED_DATA_DIR="${RAMENO_SHARED_DATA_DIR}"
      RAMENO_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
      RAMENO_CLI="$<$<TARGET_EXISTS:rameno_cli>:$<TARGET_FILE:rameno_cli>>")
    # The fixed-size solver's tests run on the shipped humanoid (io reads it).
    if(module STREQUAL "ik")
      target_link_libraries(rameno_${module}_tests PRIVATE rameno_io)
    endif()
    if(TARGET rameno_cli AND module STREQUAL "apps")
      add_dependencies(rameno_${module}_tests rameno_cli)
    endif()
    # Each test is labelled with its module: `ctest -L '^io$'` runs one module's tests (make sanitize).
    gtest_discover_tests(rameno_${module}_tests DISCOVERY_MODE PRE_TEST
                         WORKING_DIRECTORY ${PROJECT_BINARY_DIR} PROPERTIES LABELS ${module})
  endif()
endforeach()

# find_package(rameno) works for a consumer: install into a scratch prefix, build tests/consumer.
add_test(NAME consumer.find_package
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${PROJECT_BINARY_DIR}
    -DWORK_DIR=${PROJECT_BINARY_DIR}/consumer-check
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check.cmake)
set_tests_properties(consumer.find_package PROPERTIES TIMEOUT 600)
