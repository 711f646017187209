# rameno against Simbody's Assembler on the same chain (compare_main.cpp). Only with
# -DRAMENO_BUILD_BENCH_COMPARE=ON (make bench-compare), which needs Debian's libsimbody-dev.
find_package(Simbody REQUIRED CONFIG)
# Debian's Simbody is built without NDEBUG and some of its class layouts depend on it: its
# translation unit is compiled without NDEBUG (-UNDEBUG follows the build type's -DNDEBUG), and
# only plain types cross to the rameno side (simbody_chain.hpp).
add_library(rameno_simbody_chain STATIC simbody_chain.cpp)
target_include_directories(rameno_simbody_chain SYSTEM PRIVATE ${Simbody_INCLUDE_DIR})
target_link_libraries(rameno_simbody_chain PRIVATE ${Simbody_LIBRARIES})
target_compile_options(rameno_simbody_chain PRIVATE -UNDEBUG)
add_executable(rameno_bench_compare compare_main.cpp)
target_include_directories(rameno_bench_compare PRIVATE ${PROJECT_SOURCE_DIR}/bench)
target_link_libraries(rameno_bench_compare PRIVATE rameno rameno_simbody_chain ${Simbody_LIBRARIES} rameno_warnings)
target_compile_definitions(rameno_bench_compare PRIVATE RAMENO_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  RAMENO_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
set_target_properties(rameno_bench_compare PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
# Simbody 3.7's headers predate C++20's reversed comparison operators (ambiguous operator== on
# its index types): its translation unit is C++17.
set_target_properties(rameno_simbody_chain PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
