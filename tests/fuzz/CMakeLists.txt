# libFuzzer targets for every reader of user files (clang only: the `fuzz` preset). The readers
# are compiled here on their own, instrumented, so a fuzz build does not rebuild the engine.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "UMF_BUILD_FUZZERS needs clang (cmake --preset fuzz)")
endif()
set(core ${PROJECT_SOURCE_DIR}/core)
add_library(umf_readers STATIC
  ${core}/common/error.cpp ${core}/common/input_file.cpp ${core}/common/json_input.cpp
  ${core}/common/atomic_file.cpp ${core}/common/point_cloud.cpp ${core}/common/pose.cpp
  ${core}/common/versions.cpp ${core}/io/pcd.cpp ${core}/io/geo.cpp ${core}/io/rtk.cpp ${core}/io/time_base.cpp
  ${core}/io/nmea.cpp ${core}/io/checkpoints.cpp ${core}/io/rosbag.cpp ${core}/io/tum.cpp ${core}/export/las.cpp
  ${core}/project/project.cpp ${core}/graph/scene_graph_io.cpp)
target_include_directories(umf_readers PUBLIC ${core})
target_include_directories(umf_readers SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(umf_readers PRIVATE ${PCL_DEFINITIONS})
target_compile_options(umf_readers PUBLIC -fsanitize=fuzzer-no-link,address,undefined
                       -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
target_link_libraries(umf_readers
  PUBLIC Eigen3::Eigen tl::expected
  PRIVATE nlohmann_json::nlohmann_json TBB::tbb Ceres::ceres ${PCL_LIBRARIES} ${OpenCV_LIBS}
          PkgConfig::GEOGRAPHICLIB PkgConfig::LIBLZ4 BZip2::BZip2)

foreach(target pcd nmea rtk_csv tum rosbag las project checkpoints step_cache)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE umf_readers)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
