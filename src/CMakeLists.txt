# src: the Chopper core, one folder per stage of the flow (input → search → structure →
# connectors, labels → parts → kit) and the orchestration at the top. Talks to vdb_ops and fem
# through their value types; includes no OpenVDB header.
# The viewer's script is built into the executable; three.js is copied from Debian's libjs-three
# at run time (found here; $CHOPPER_THREE_JS_DIR overrides).
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/kit/viewer/viewer.js CHOPPER_VIEWER_JS)
configure_file(kit/viewer/viewer_script.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/viewer_script.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS kit/viewer/viewer.js)
find_path(CHOPPER_THREE_JS_DIR build/three.min.js PATHS /usr/share/javascript/three)
if(NOT CHOPPER_THREE_JS_DIR)
  message(WARNING "three.js (libjs-three) not found: kits will have no 3D viewer")
  set(CHOPPER_THREE_JS_DIR /usr/share/javascript/three)
endif()
find_package(OpenMesh REQUIRED)

add_library(chopper_core STATIC
  # input/: reading the model and the user's guidance, units, printer, material, resolution
  input/read_mesh.cpp
  input/read_stl.cpp
  input/read_obj.cpp
  input/read_ply.cpp
  input/read_off.cpp
  input/model_input.cpp
  input/printer.cpp
  input/material.cpp
  input/guidance.cpp
  input/resolution.cpp
  input/load_stage.cpp
  input/grid_plan.cpp
  input/level_set_stage.cpp
  # search/: the BSP beam search (Section 3.1-3.2) and the stages that prepare it
  search/candidate_normals.cpp
  search/obb.cpp
  search/objectives.cpp
  search/connector_feasibility.cpp
  search/cut_evaluation.cpp
  search/fragility_rays.cpp
  search/beam_search.cpp
  search/independent_search.cpp
  search/grid_partition.cpp
  search/guillotine_partition.cpp
  search/symmetry.cpp
  search/search_grid_stage.cpp
  search/seam_penalty_stage.cpp
  search/search_stage.cpp
  # structure/: the FEM under self-weight on the search grid (Section 3.2.3)
  structure/structure_analysis.cpp
  structure/structure_stage.cpp
  structure/verify_fem_stage.cpp
  # connectors/, labels/: what goes onto the cut faces (Section 3.3)
  connectors/connector.cpp
  connectors/connector_shapes.cpp
  connectors/tongue.cpp
  connectors/joint_capacity.cpp
  connectors/annealing.cpp
  connectors/connector_placement.cpp
  labels/stroke_font.cpp
  labels/label_shape.cpp
  labels/label_placement.cpp
  # parts/: each leaf built on its fine grid, checked, placed on the bed; pins
  parts/part_stage.cpp
  parts/print_placement.cpp
  parts/pins.cpp
  parts/simplify_mesh.cpp
  # kit/: what is written: files, pictures, report, assembly guide, plates, estimates
  kit/mesh_writer.cpp
  kit/write_3mf.cpp
  kit/output_folder.cpp
  kit/report.cpp
  kit/print_estimate.cpp
  kit/png_image.cpp
  kit/preview_render.cpp
  kit/stress_image.cpp
  kit/part_files.cpp
  kit/kit_pictures.cpp
  kit/explode.cpp
  kit/plate_packing.cpp
  kit/plate_files.cpp
  kit/assembly_guide.cpp
  kit/up_guess.cpp
  kit/runner_ups.cpp
  kit/kit_viewer.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/viewer_script.cpp
  # the orchestration: options → settings, the pipeline, its report, the fit-test command
  run_settings.cpp
  stage_reports.cpp
  pipeline.cpp
  fit_test.cpp
  progress.cpp
  stop_request.cpp
)
add_library(chopper::core ALIAS chopper_core)
target_include_directories(chopper_core PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(chopper_core PRIVATE CHOPPER_VERSION="${PROJECT_VERSION}"
                                               CHOPPER_THREE_JS_DIR="${CHOPPER_THREE_JS_DIR}")
target_link_libraries(chopper_core
  PUBLIC chopper::vdb_ops chopper::fem
  PRIVATE nlohmann_json::nlohmann_json TBB::tbb PNG::PNG PkgConfig::LIB3MF OpenMeshCore
          OpenMeshTools chopper_warnings)
