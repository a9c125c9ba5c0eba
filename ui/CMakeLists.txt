# umf_ui: the application layer (main window, docks, actions, undo stack, engine controller).
add_library(umf_ui STATIC
  main_window.h main_window.cpp
  overlay_lines.h overlay_lines.cpp
  parameter_labels.h parameter_labels.cpp
  engine_controller.h engine_controller.cpp
  about_dialog.h about_dialog.cpp
  preferences_dialog.h preferences_dialog.cpp
  language.h language.cpp
  sessions_panel.h sessions_panel.cpp
  rtk_panel.h rtk_panel.cpp
  project_document.h project_document.cpp
  pipeline_controller.h pipeline_controller.cpp
  loop_text.h loop_text.cpp
  scene_graph_panel.h scene_graph_panel.cpp
  loops_panel.h loops_panel.cpp
  optimisation_panel.h optimisation_panel.cpp
  overlap_panel.h overlap_panel.cpp
  checkpoints_panel.h checkpoints_panel.cpp
  export_dialog.h export_dialog.cpp
  cluster_dialog.h cluster_dialog.cpp
  ${PROJECT_SOURCE_DIR}/resources/resources.qrc
)
set_target_properties(umf_ui PROPERTIES AUTOMOC ON AUTORCC ON)
target_include_directories(umf_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(umf_ui PUBLIC umf_widgets Qt6::Widgets Qt6::Concurrent Qt6::Svg)
umf_project_target(umf_ui)

# Translations: every visible string goes through tr(); the .qm files are compiled into the GUI
# under :/i18n. `cmake --build . --target update_translations` refreshes the .ts from sources.
if(UMF_BUILD_GUI)
  file(GLOB UMF_TR_SOURCES ${PROJECT_SOURCE_DIR}/ui/*.cpp ${PROJECT_SOURCE_DIR}/ui/*.h
       ${PROJECT_SOURCE_DIR}/widgets/*.cpp ${PROJECT_SOURCE_DIR}/widgets/*.h
       ${PROJECT_SOURCE_DIR}/app/main_gui.cpp)
  qt_add_translations(umf_ui
    TS_FILES ${PROJECT_SOURCE_DIR}/translations/uav-mapfusion_zh_CN.ts
    SOURCES ${UMF_TR_SOURCES}
    RESOURCE_PREFIX /i18n
    LUPDATE_OPTIONS -no-obsolete -locations none)
endif()
