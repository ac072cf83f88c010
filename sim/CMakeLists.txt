# Time-domain simulation: CVODE (Debian's libsundials-dev) integrates the
# rigid ring's stiff contact; the model stays free of the integrator.
add_library(mcswift_sim integrate.cc drum.cc)
target_include_directories(mcswift_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mcswift_sim PUBLIC mcswift::model PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial
  SUNDIALS::sunlinsoldense SUNDIALS::sunmatrixdense mcswift_warnings)
add_library(mcswift::sim ALIAS mcswift_sim)
