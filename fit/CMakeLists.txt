add_library(mcswift_fit static_fit.cc contact_fit.cc enveloping.cc relaxation.cc modal.cc ring_fit.cc)
target_include_directories(mcswift_fit PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mcswift_fit PUBLIC mcswift::model mcswift::data mcswift::sim Ceres::ceres NLopt::nlopt Eigen3::Eigen
  PRIVATE PkgConfig::FFTW3 PkgConfig::HARMINV mcswift_warnings)
add_library(mcswift::fit ALIAS mcswift_fit)
