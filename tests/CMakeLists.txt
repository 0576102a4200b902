find_package(Catch2 REQUIRED)
include(Catch)
add_executable(chopper_tests
  test_main.cpp
)
target_link_libraries(chopper_tests PRIVATE chopper::core Catch2::Catch2 chopper_warnings)
catch_discover_tests(chopper_tests)
