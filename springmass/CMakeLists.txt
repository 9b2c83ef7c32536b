# The paper's solver: edge springs equivalent to CST, lumped masses, explicit central differences.
add_library(springmass STATIC material.cpp membrane.cpp pressure.cpp simulation.cpp
            hinge_law.cpp hinge_drive.cpp)
target_include_directories(springmass PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(springmass PUBLIC geometry Eigen3::Eigen PRIVATE GSL::gsl)
