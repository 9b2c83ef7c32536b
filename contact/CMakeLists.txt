# Self-contact of membrane meshes (papers/physics.md §2): point-triangle and edge-edge penalty
# repulsion with damping and Coulomb friction, bounding-volume-tree broad phase. Depends only on
# geometry and Eigen so that both solvers (springmass, fem_reference) can use it.
add_library(contact STATIC params.cpp kernels.cpp box_tree.cpp contact_model.cpp velocity_filter.cpp)
target_include_directories(contact PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(contact PUBLIC geometry Eigen3::Eigen)
