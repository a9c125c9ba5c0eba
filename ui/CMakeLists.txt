# umf_ui: the application layer (main window, docks, actions, undo stack, engine controller).
add_library(umf_ui STATIC
  main_window.h main_window.cpp
  engine_controller.h engine_controller.cpp
  about_dialog.h about_dialog.cpp
  preferences_dialog.h preferences_dialog.cpp
  ${PROJECT_SOURCE_DIR}/resources/resources.qrc
)
set_target_properties(umf_ui PROPERTIES AUTOMOC ON AUTORCC ON)
target_include_directories(umf_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(umf_ui PUBLIC umf_widgets Qt6::Widgets Qt6::Concurrent Qt6::Svg)
umf_project_target(umf_ui)
