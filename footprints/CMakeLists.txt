# OpenCV (Debian's libopencv-dev 4.6): image I/O, morphology, components,
# hulls, and the checkerboard homography (calib3d) -- well kept and packaged,
# so nothing of this is written here.
add_library(mcswift_footprints footprint.cc render.cc)
target_include_directories(mcswift_footprints PUBLIC ${PROJECT_SOURCE_DIR} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(mcswift_footprints PUBLIC ${OpenCV_LIBS} PRIVATE mcswift::data mcswift_warnings)
add_library(mcswift::footprints ALIAS mcswift_footprints)
