# The library: one shared object so that the stock MRPT apps can load it
# (LD_PRELOAD / rawlog-edit -p) and find our map and observation classes.
file(GLOB_RECURSE SPF_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(spf SHARED ${SPF_SOURCES})
target_include_directories(spf PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(spf PUBLIC
  mrpt::maps mrpt::obs mrpt::slam mrpt::topography
  GDAL::GDAL ${OpenCV_LIBS} yaml-cpp Eigen3::Eigen)
target_include_directories(spf SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
