# fem: the voxel finite-element solver (Eigen, TBB) and its tetrahedral check (TetGen). Never
# includes src/.
find_path(TETGEN_INCLUDE_DIR tetgen.h REQUIRED)
find_library(TETGEN_LIBRARY NAMES tet tetgen REQUIRED)
add_library(chopper_fem STATIC
  hex_element.cpp
  voxel_fem.cpp
  validation.cpp
  tet_fem.cpp
)
add_library(chopper::fem ALIAS chopper_fem)
target_include_directories(chopper_fem PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(chopper_fem SYSTEM PRIVATE ${TETGEN_INCLUDE_DIR})
# tetgen.h declares the library entry point only with TETLIBRARY, as Debian's libtet is built.
set_source_files_properties(tet_fem.cpp PROPERTIES COMPILE_DEFINITIONS TETLIBRARY)
target_link_libraries(chopper_fem PUBLIC Eigen3::Eigen PRIVATE TBB::tbb ${TETGEN_LIBRARY}
                      chopper_warnings)
