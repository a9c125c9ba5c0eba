# umf_pdf: HTML printed to PDF (Qt Gui only), shared by the GUI and the CLI's `report`.
add_library(umf_pdf STATIC html_pdf.h html_pdf.cpp)
target_include_directories(umf_pdf PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(umf_pdf PUBLIC Qt6::Gui Qt6::Svg)
umf_project_target(umf_pdf)

# umf_widgets: reusable Qt6 widgets (VTK viewport, plots, graph view). Knows nothing of ui/.
add_library(umf_widgets STATIC
  point_cloud_viewport.h point_cloud_viewport.cpp
  series_plot.h series_plot.cpp
  graph_view.h graph_view.cpp
  retranslator.h retranslator.cpp
)
set_target_properties(umf_widgets PROPERTIES AUTOMOC ON)
target_include_directories(umf_widgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(umf_widgets PUBLIC QT_NO_KEYWORDS)
target_link_libraries(umf_widgets
  PUBLIC umf_core umf_pdf Qt6::Widgets Qt6::OpenGLWidgets Qt6::Charts
  PRIVATE ${VTK_LIBRARIES} Fontconfig::Fontconfig)
umf_project_target(umf_widgets)
vtk_module_autoinit(TARGETS umf_widgets MODULES ${VTK_LIBRARIES})
