# Qt Test suites, one executable per concept, registered with CTest under labels
# core / gui / slow / packaging so a developer can run a subset (ctest -L core).
set(UMF_TEST_ARTIFACTS ${CMAKE_BINARY_DIR}/test-artifacts)
file(MAKE_DIRECTORY ${UMF_TEST_ARTIFACTS})
get_filename_component(UMF_SHARED_DIR ${PROJECT_SOURCE_DIR}/../shared ABSOLUTE)

# umf_add_test(<name> SOURCES ... LIBS ... LABELS ... [TIMEOUT s])
function(umf_add_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  set_target_properties(${name} PROPERTIES AUTOMOC ON)
  target_link_libraries(${name} PRIVATE Qt6::Test ${T_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    UMF_TEST_ARTIFACTS="${UMF_TEST_ARTIFACTS}" UMF_SHARED_DIR="${UMF_SHARED_DIR}"
    UMF_SOURCE_DIR="${PROJECT_SOURCE_DIR}" UMF_BINARY_DIR="${CMAKE_BINARY_DIR}"
    QT_NO_KEYWORDS)
  umf_project_target(${name})
  add_test(NAME ${name} COMMAND ${name})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  # Qt Test's own watchdog stops one test function after 300 s; let CTest's timeout be the
  # only limit, so that a slow test function on a busy machine is not cut short early.
  math(EXPR function_timeout_ms "${T_TIMEOUT} * 1000")
  set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT}
                       ENVIRONMENT "QTEST_FUNCTION_TIMEOUT=${function_timeout_ms}")
endfunction()

add_test(NAME layout_rules
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/check_layout.cmake)
set_tests_properties(layout_rules PROPERTIES LABELS "core;packaging")
# The check must also fail: a tree that breaks each rule once, one test per rule's message.
set(bad_tree ${CMAKE_CURRENT_BINARY_DIR}/layout_violations)
file(WRITE ${bad_tree}/core/bad.cpp "#include <QString>\n")
file(WRITE ${bad_tree}/widgets/bad.cpp "#include \"ui/main_window.h\"\n")
file(WRITE ${bad_tree}/core/graph/upward.cpp "#include \"pipeline/run.h\"\n")
file(WRITE ${bad_tree}/core/place/sibling.h "#include \"rtk/dtw.h\"\n")
file(WRITE ${bad_tree}/core/rtk/own_folder.cpp "#include \"rtk/dtw.h\"\n")
file(WRITE ${bad_tree}/core/pipeline/downward.cpp "#include \"graph/loops.h\"\n")
file(WRITE ${bad_tree}/core/unplaced/new.cpp "#include \"common/error.h\"\n")
set(layout_rule_messages
    qt_free "core/ must stay Qt-free.*bad.cpp"
    rooms "widgets/ must not include app, ui: [^\n]*widgets/bad.cpp"
    upward "core/graph/ \\(layer 4\\) must not include core/pipeline/ \\(layer 6\\)"
    sibling "core/place/ \\(layer 2\\) must not include core/rtk/ \\(layer 2\\)"
    new_folder "core/unplaced/ has no layer")
while(layout_rule_messages)
  list(POP_FRONT layout_rule_messages rule pattern)
  add_test(NAME layout_rules_catch_${rule}
           COMMAND ${CMAKE_COMMAND} -DROOT=${bad_tree} -P ${PROJECT_SOURCE_DIR}/cmake/check_layout.cmake)
  set_tests_properties(layout_rules_catch_${rule} PROPERTIES LABELS "core;packaging"
                       PASS_REGULAR_EXPRESSION "${pattern}")
endwhile()
# …and a lower layer used from a higher one is no violation.
add_test(NAME layout_rules_allow_downward_includes
         COMMAND ${CMAKE_COMMAND} -DROOT=${bad_tree} -P ${PROJECT_SOURCE_DIR}/cmake/check_layout.cmake)
set_tests_properties(layout_rules_allow_downward_includes PROPERTIES LABELS "core;packaging"
                     FAIL_REGULAR_EXPRESSION "downward.cpp|own_folder.cpp" PASS_REGULAR_EXPRESSION "Layout rules broken")

add_subdirectory(core)
# The demo preset run as a job on a single-node Slurm cluster started by scripts/slurm-local.sh
# equals the same run on this machine (poses to 1e-6 m, LAS point records); skipped without
# slurm-wlm and munge.
add_test(NAME cluster_slurm_run_equals_local
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/test_slurm_run.sh
                 $<TARGET_FILE:uav-mapfusion-cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(cluster_slurm_run_equals_local PROPERTIES
                     LABELS cluster SKIP_RETURN_CODE 77 TIMEOUT 900 RESOURCE_LOCK slurm)
# The demo project as a batch workflow of Slurm job arrays (prepare, solve, export parts,
# merge) gives the poses and the map `run` gives; a killed export task and a resubmission
# redo only that part and the merge.
add_test(NAME cluster_batch_workflow_equals_run
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/test_slurm_batch.sh
                 $<TARGET_FILE:uav-mapfusion-cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(cluster_batch_workflow_equals_run PROPERTIES
                     LABELS cluster SKIP_RETURN_CODE 77 TIMEOUT 1200 RESOURCE_LOCK slurm)
if(UMF_BUILD_GUI)
  add_subdirectory(gui)
  add_test(NAME gui_has_no_qt5
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/packaging/check_no_qt5.sh $<TARGET_FILE:uav-mapfusion>)
  set_tests_properties(gui_has_no_qt5 PROPERTIES LABELS "gui;packaging")
  # The committed catalogue matches the sources' tr() strings (lupdate into a copy), and the
  # check fails when a source gains a string the catalogue lacks.
  set(catalogue_check ${CMAKE_CURRENT_SOURCE_DIR}/packaging/check_catalogue_current.sh)
  add_test(NAME translations_catalogue_current
           COMMAND bash ${catalogue_check} ${PROJECT_SOURCE_DIR} $<TARGET_FILE:Qt6::lupdate>)
  set(untranslated_source ${CMAKE_CURRENT_BINARY_DIR}/untranslated_string.cpp)
  file(WRITE ${untranslated_source}
       "#include <QCoreApplication>\nconst char* untranslated() {\n  return QT_TRANSLATE_NOOP("
       "\"umf::ui::MainWindow\", \"A string nobody translated\");\n}\n")
  add_test(NAME translations_catalogue_check_catches_new_string
           COMMAND bash ${catalogue_check} ${PROJECT_SOURCE_DIR} $<TARGET_FILE:Qt6::lupdate>
                   ${untranslated_source})
  set_tests_properties(translations_catalogue_current
                       translations_catalogue_check_catches_new_string
                       PROPERTIES LABELS "gui;packaging")
  set_tests_properties(translations_catalogue_check_catches_new_string PROPERTIES
                       PASS_REGULAR_EXPRESSION "umf::ui::MainWindow [|] A string nobody translated")
endif()
if(UMF_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
