# tools: the executables. Each main is thin and maps module results onto exit codes.
add_executable(chopper-vdb chopper-vdb/main.cpp chopper-vdb/common_options.cpp
  chopper-vdb/cli_options.cpp chopper-vdb/batch.cpp chopper-vdb/fit_test_command.cpp
  chopper-vdb/info_command.cpp)
target_compile_definitions(chopper-vdb PRIVATE CHOPPER_VERSION="${PROJECT_VERSION}")
target_link_libraries(chopper-vdb PRIVATE chopper::core Boost::program_options TBB::tbb
  nlohmann_json::nlohmann_json chopper_warnings)

add_executable(chopper-make-samples make-samples/main.cpp)
target_link_libraries(chopper-make-samples PRIVATE chopper::core chopper_warnings)

# Benchmarks that need C++ (the others are Python drivers of the real executable).
add_executable(chopper-fem-bench bench/fem_bench.cpp)
target_link_libraries(chopper-fem-bench PRIVATE chopper::core chopper_warnings)

add_executable(chopper-fidelity bench/fidelity.cpp)
target_link_libraries(chopper-fidelity PRIVATE chopper::core nlohmann_json::nlohmann_json
  chopper_warnings)
