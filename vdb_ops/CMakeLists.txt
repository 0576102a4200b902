# vdb_ops: every OpenVDB operation, behind the opaque SdfGrid. Never includes src/.
add_library(chopper_vdb_ops STATIC
  triangle_mesh.cpp
  mesh_topology.cpp
  winding_number.cpp
  sdf_grid.cpp
  mesh_to_sdf.cpp
  sdf_to_mesh.cpp
  sdf_from_function.cpp
  sdf_sampling.cpp
  clip_by_planes.cpp
  shape_csg.cpp
  hollow.cpp
  part_level_set.cpp
  plane_section.cpp
  closest_point.cpp
  close_holes.cpp
  exact_outer_surface.cpp
  polygon_triangulation.cpp
  snap_to_surface.cpp
  surface_sides.cpp
  triangle_band.cpp
)
add_library(chopper::vdb_ops ALIAS chopper_vdb_ops)
target_include_directories(chopper_vdb_ops PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(chopper_vdb_ops PRIVATE OpenVDB::openvdb TBB::tbb chopper_warnings)
