# OpenCV (Debian's libopencv-dev 4.6): image I/O, morphology, components,
# hulls, and the checkerboard homography (calib3d) -- well kept and packaged,
# so nothing of this is written here.
#
# imgcodecs is linked only into a module opened on first use (codec.h says
# why): nothing else may link opencv_imgcodecs, or every process pays its
# ~120 libraries at start-up again (Cli.OnlyCommandsWithImagesLoadTheImageCodecs).
add_library(mcswift_imgcodec MODULE codec_module.cc)
target_include_directories(mcswift_imgcodec PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(mcswift_imgcodec PRIVATE opencv_core opencv_imgcodecs)
set_target_properties(mcswift_imgcodec PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden)

add_library(mcswift_footprints footprint.cc render.cc codec.cc)
target_include_directories(mcswift_footprints PUBLIC ${PROJECT_SOURCE_DIR} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(mcswift_footprints PUBLIC opencv_core opencv_imgproc opencv_calib3d ${CMAKE_DL_LIBS}
  PRIVATE mcswift::data mcswift_warnings)
target_compile_definitions(mcswift_footprints PRIVATE MCSWIFT_IMGCODEC_MODULE="$<TARGET_FILE:mcswift_imgcodec>")
add_dependencies(mcswift_footprints mcswift_imgcodec)
add_library(mcswift::footprints ALIAS mcswift_footprints)
