# fem: the voxel finite-element solver (Eigen, TBB). Never includes src/.
add_library(chopper_fem STATIC
  hex_element.cpp
  voxel_fem.cpp
  validation.cpp
)
add_library(chopper::fem ALIAS chopper_fem)
target_include_directories(chopper_fem PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(chopper_fem PUBLIC Eigen3::Eigen PRIVATE TBB::tbb chopper_warnings)
