# Triangle surface meshes: gmsh-generated reference shapes, .msh v4.1 and .vtu/.pvd output.
add_library(geometry STATIC
  gmsh_session.cpp
  mesh.cpp
  msh_io.cpp
  shapes.cpp
  vtu_writer.cpp)
target_include_directories(geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(geometry PUBLIC Eigen3::Eigen PRIVATE gmsh_api)
