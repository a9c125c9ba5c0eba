# Finds every third-party package in the order that works on Debian 12 (BUILD_NOTES.md):
# Qt6 first, then PCL with VTK hidden (its config drags in VTK's Qt5 module), then VTK's
# non-Qt modules.
if(UMF_BUILD_GUI OR UMF_BUILD_TESTS)
  set(UMF_QT_COMPONENTS Core Test)
  if(UMF_BUILD_GUI)
    list(APPEND UMF_QT_COMPONENTS Gui Widgets OpenGL OpenGLWidgets Charts Svg Concurrent
         LinguistTools)
  endif()
  find_package(Qt6 6.4 REQUIRED COMPONENTS ${UMF_QT_COMPONENTS})
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(tl-expected REQUIRED)
find_package(TBB REQUIRED)
find_package(Ceres 2.1 REQUIRED)
# OpenCV: only the Qt-free modules. Debian's OpenCVConfig.cmake ships with the whole
# libopencv-dev (highgui pulls Qt5), so the three modules are located directly.
find_path(OpenCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
set(OpenCV_LIBS "")
foreach(module core imgproc imgcodecs)
  find_library(OpenCV_${module}_LIBRARY opencv_${module} REQUIRED)
  add_library(OpenCV::${module} SHARED IMPORTED)
  set_target_properties(OpenCV::${module} PROPERTIES IMPORTED_LOCATION ${OpenCV_${module}_LIBRARY}
                        INTERFACE_INCLUDE_DIRECTORIES ${OpenCV_INCLUDE_DIR})
  list(APPEND OpenCV_LIBS OpenCV::${module})
endforeach()
find_package(PkgConfig REQUIRED)
pkg_check_modules(GEOGRAPHICLIB REQUIRED IMPORTED_TARGET geographiclib)
pkg_check_modules(LIBLZ4 REQUIRED IMPORTED_TARGET liblz4)
find_package(BZip2 REQUIRED)

set(CMAKE_DISABLE_FIND_PACKAGE_VTK TRUE)
find_package(PCL 1.13 REQUIRED COMPONENTS common io kdtree search features registration
             filters segmentation sample_consensus)
unset(CMAKE_DISABLE_FIND_PACKAGE_VTK)

if(UMF_BUILD_GUI)
  find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel CommonColor
               CommonTransforms RenderingCore RenderingOpenGL2 RenderingAnnotation
               RenderingFreeType RenderingLOD InteractionStyle)
  # The viewport finds a font file for non-Latin colour-bar titles (VTK's fonts are Latin only).
  find_package(Fontconfig REQUIRED)
endif()

if(UMF_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
