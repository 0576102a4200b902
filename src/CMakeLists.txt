# src: the Chopper core (input, resolution, pipeline, report). Talks to vdb_ops and fem through
# their value types; includes no OpenVDB header.
add_library(chopper_core STATIC
  io/read_mesh.cpp
  io/read_stl.cpp
  io/read_obj.cpp
  io/read_ply.cpp
  io/read_off.cpp
  io/mesh_writer.cpp
  io/write_3mf.cpp
  printer.cpp
  progress.cpp
  model_input.cpp
  resolution.cpp
  output_folder.cpp
  report.cpp
  print_placement.cpp
  print_estimate.cpp
  png_image.cpp
  preview_render.cpp
  structure_analysis.cpp
  stress_image.cpp
  search/candidate_normals.cpp
  search/obb.cpp
  search/objectives.cpp
  search/connector_feasibility.cpp
  search/cut_evaluation.cpp
  search/fragility_rays.cpp
  search/beam_search.cpp
  search/grid_partition.cpp
  search/symmetry.cpp
  material.cpp
  connectors/connector.cpp
  connectors/connector_shapes.cpp
  connectors/annealing.cpp
  connectors/connector_placement.cpp
  labels/stroke_font.cpp
  labels/label_shape.cpp
  labels/label_placement.cpp
  fit_test.cpp
  guidance.cpp
  plate_packing.cpp
  plate_files.cpp
  assembly_guide.cpp
  stop_request.cpp
  pipeline.cpp
)
add_library(chopper::core ALIAS chopper_core)
target_include_directories(chopper_core PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(chopper_core PRIVATE CHOPPER_VERSION="${PROJECT_VERSION}")
target_link_libraries(chopper_core
  PUBLIC chopper::vdb_ops chopper::fem
  PRIVATE nlohmann_json::nlohmann_json TBB::tbb PNG::PNG PkgConfig::LIB3MF chopper_warnings)
