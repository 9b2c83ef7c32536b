# Triangle surface meshes: gmsh-generated reference shapes, fold patterns, proximity queries,
# .msh v4.1, .vtu/.pvd and .dxf output. Every .cpp in this folder belongs to the library.
file(GLOB geometry_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(geometry STATIC ${geometry_sources})
target_include_directories(geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(geometry PUBLIC Eigen3::Eigen PRIVATE gmsh_api CGAL::CGAL dxflib_api)
