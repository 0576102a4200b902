find_package(Catch2 REQUIRED)
include(Catch)

set(CHOPPER_TEST_DEFINITIONS
  CHOPPER_EXE="$<TARGET_FILE:chopper-vdb>"
  CHOPPER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The default suite: fast unit, property and end-to-end tests.
add_executable(chopper_tests
  test_main.cpp
  vdb_ops/test_mesh_topology.cpp
  vdb_ops/test_winding_number.cpp
  vdb_ops/test_mesh_to_sdf.cpp
  vdb_ops/test_sdf_to_mesh.cpp
  vdb_ops/test_hollow.cpp
  vdb_ops/test_part_level_set.cpp
  vdb_ops/test_triangle_band.cpp
  vdb_ops/test_clip_by_planes.cpp
  vdb_ops/test_dense_copy.cpp
  vdb_ops/test_snap_to_surface.cpp
  vdb_ops/test_exact_outer_surface.cpp
  vdb_ops/test_polygon_triangulation.cpp
  vdb_ops/test_close_holes.cpp
  vdb_ops/test_surface_sides.cpp
  vdb_ops/test_plane_section.cpp
  src/test_readers.cpp
  src/test_printer.cpp
  src/test_search.cpp
  src/test_connectors.cpp
  src/test_plates_guidance.cpp
  src/test_viewer.cpp
  src/test_part_surface.cpp
  fem/test_hex_element.cpp
  fem/test_voxel_fem.cpp
  fem/test_tet_fem.cpp
  e2e/test_cli.cpp
  e2e/test_kit.cpp
)
target_include_directories(chopper_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(chopper_tests PRIVATE ${CHOPPER_TEST_DEFINITIONS})
target_link_libraries(chopper_tests PRIVATE chopper::core Catch2::Catch2 chopper_warnings)
# (The internals test reads OpenVDB grids: vdb_ops/detail headers.)
target_link_libraries(chopper_tests PRIVATE OpenVDB::openvdb)
add_dependencies(chopper_tests chopper-vdb)
# Sanitizer builds read the leak suppressions for third-party libraries.
set(CHOPPER_TEST_ENV "")
if(CHOPPER_SANITIZE)
  set(CHOPPER_TEST_ENV "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan_suppressions.txt")
endif()
# --warn NoTests: a CTest test whose name matches no Catch test fails instead of passing with
# nothing run (a ';' in a test's name splits it in two for CTest).
catch_discover_tests(chopper_tests TEST_SPEC "~[slow]" EXTRA_ARGS --warn NoTests
                     PROPERTIES LABELS "unit" ENVIRONMENT "${CHOPPER_TEST_ENV}")
catch_discover_tests(chopper_tests TEST_SPEC "[slow]" TEST_PREFIX "slow:" EXTRA_ARGS --warn NoTests
                     PROPERTIES LABELS "slow" ENVIRONMENT "${CHOPPER_TEST_ENV}")

# Every model of ../shared/models through the real executable (label "models"; CI runs it).
add_executable(chopper_model_tests test_main.cpp models/test_shared_models.cpp)
target_include_directories(chopper_model_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(chopper_model_tests PRIVATE ${CHOPPER_TEST_DEFINITIONS})
target_link_libraries(chopper_model_tests PRIVATE chopper::core Catch2::Catch2 chopper_warnings)
add_dependencies(chopper_model_tests chopper-vdb)
target_link_libraries(chopper_tests PRIVATE nlohmann_json::nlohmann_json)
target_link_libraries(chopper_model_tests PRIVATE nlohmann_json::nlohmann_json)

# One CTest test per model file in ../shared/models (the test scales it to 200 mm).
set(CHOPPER_MODELS_DIR "${PROJECT_SOURCE_DIR}/../shared/models")
file(GLOB_RECURSE model_files LIST_DIRECTORIES false RELATIVE "${CHOPPER_MODELS_DIR}"
  "${CHOPPER_MODELS_DIR}/*.stl" "${CHOPPER_MODELS_DIR}/*.obj" "${CHOPPER_MODELS_DIR}/*.ply"
  "${CHOPPER_MODELS_DIR}/*.off")
list(FILTER model_files EXCLUDE REGEX "^sources/")
if(model_files)
  foreach(model IN LISTS model_files)
    add_test(NAME "model:${model}" COMMAND chopper_model_tests)
    set_tests_properties("model:${model}" PROPERTIES LABELS "models"
      ENVIRONMENT "CHOPPER_MODEL=${CHOPPER_MODELS_DIR}/${model};${CHOPPER_TEST_ENV}")
  endforeach()
else()
  add_test(NAME "model:none" COMMAND chopper_model_tests)
  set_tests_properties("model:none" PROPERTIES LABELS "models")
endif()

# Real-client checks (label "clients"; not in tools/test.sh, ~15 min): every benchmark model's
# parts through admesh and PrusaSlicer, and the volume accounting. Models under ../shared that
# are absent get no test.
add_executable(chopper_client_tests test_main.cpp clients/test_real_clients.cpp)
target_include_directories(chopper_client_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(chopper_client_tests PRIVATE ${CHOPPER_TEST_DEFINITIONS})
target_link_libraries(chopper_client_tests PRIVATE chopper::core Catch2::Catch2
                      nlohmann_json::nlohmann_json chopper_warnings)
add_dependencies(chopper_client_tests chopper-vdb)
file(STRINGS "${PROJECT_SOURCE_DIR}/tools/bench/benchmark_models.tsv" benchmark_lines)
foreach(line IN LISTS benchmark_lines)
  if(line MATCHES "^#" OR line STREQUAL "")
    continue()
  endif()
  string(REPLACE "\t" ";" fields "${line}")
  list(GET fields 0 job_name)
  list(GET fields 1 job_file)
  list(GET fields 2 job_printer)
  list(GET fields 3 job_size)
  if(job_file MATCHES "^samples/")
    set(job_path "${PROJECT_SOURCE_DIR}/${job_file}")
  else()
    set(job_path "${CHOPPER_MODELS_DIR}/${job_file}")
  endif()
  if(EXISTS "${job_path}")
    string(REGEX REPLACE "[^A-Za-z0-9_.@-]+" "_" test_name "${job_name}")
    add_test(NAME "clients:${test_name}" COMMAND chopper_client_tests)
    set_tests_properties("clients:${test_name}" PROPERTIES LABELS "clients"
      ENVIRONMENT "CHOPPER_CLIENT_JOB=${job_name}|${job_file}|${job_printer}|${job_size};${CHOPPER_TEST_ENV}")
  endif()
endforeach()
