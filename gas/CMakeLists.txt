# Multi-compartment gas model (Eq 13-24) and its integrators (GSL gsl_odeiv2, SUNDIALS CVODE/ARKODE).
add_library(gas STATIC gas_properties.cpp network.cpp integrators.cpp)
target_include_directories(gas PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gas PUBLIC Eigen3::Eigen
  PRIVATE GSL::gsl SUNDIALS::cvode_shared SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared
          SUNDIALS::sunlinsoldense_shared SUNDIALS::sunmatrixdense_shared SUNDIALS::sunnonlinsolfixedpoint_shared)
