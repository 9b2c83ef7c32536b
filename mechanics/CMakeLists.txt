# What both solvers share (README "Layout"): the material law and the membrane model, the tension
# field, the central-difference integrator and its energy book, the follower pressure, the hinge
# law and drive, the cables, kinetic damping and the steady-state rule; the kernels' threads
# (parallel.cpp). Depends on geometry only.
add_library(mechanics STATIC material.cpp central_difference.cpp follower_pressure.cpp hinge_law.cpp hinge_drive.cpp cable.cpp parallel.cpp)
target_include_directories(mechanics PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mechanics PUBLIC geometry Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE GSL::gsl)
