# Engine unit tests. They use test-fixture plugins built here, never the real plugins, so the
# engine is tested with no concrete plugin present.
set(FIXTURE_ROOT ${PROJECT_BINARY_DIR}/test-fixtures)

# fixture(<name> <folder> <source> [DEFINES ...] [OPTIONS ...]): a fixture plugin in
# FIXTURE_ROOT/<folder>, compiled with the extra DEFINES and compiler OPTIONS.
function(ladder_fixture name folder source)
  cmake_parse_arguments(ARG "" "" "DEFINES;OPTIONS" ${ARGN})
  ladder_add_plugin(fixture_${name} KIND controller SOURCES fixtures/${source}
                    OUTPUT_DIRECTORY ${FIXTURE_ROOT}/${folder} NO_INSTALL)
  set_target_properties(ladder_plugin_fixture_${name} PROPERTIES OUTPUT_NAME ${name})
  target_compile_definitions(ladder_plugin_fixture_${name} PRIVATE ${ARG_DEFINES})
  target_compile_options(ladder_plugin_fixture_${name} PRIVATE ${ARG_OPTIONS})
  set(LADDER_FIXTURE_TARGETS ${LADDER_FIXTURE_TARGETS} ladder_plugin_fixture_${name} PARENT_SCOPE)
endfunction()

set(LADDER_FIXTURE_TARGETS "")
# Usable plugins.
ladder_fixture(go_to_goal plugins go_to_goal_controller.cc)
ladder_fixture(kinematic plugins kinematic_world.cc)
ladder_fixture(lower_bound plugins lower_bound_solver.cc)
ladder_fixture(throws_in_create plugins faulty_controller.cc
               DEFINES FIXTURE_NAME="throws_in_create" FAULT_MODE=1)
ladder_fixture(throws_in_compute plugins faulty_controller.cc
               DEFINES FIXTURE_NAME="throws_in_compute" FAULT_MODE=2)
ladder_fixture(nan_velocity plugins faulty_controller.cc
               DEFINES FIXTURE_NAME="nan_velocity" FAULT_MODE=3)
ladder_fixture(text_param plugins text_param_controller.cc)
# Scenes (ABI 1.4): a world and a controller with scene functions only, and a controller that
# handles only more robots (not obstacles or unequal robots).
ladder_fixture(scene_world plugins scene_world.cc)
ladder_fixture(scene_controller plugins scene_controller.cc)
ladder_fixture(scene_lower_bound plugins scene_lower_bound_solver.cc)
ladder_fixture(many_only plugins scene_controller.cc
               DEFINES FIXTURE_NAME="many_only" FIXTURE_SCENE_SUPPORT=LADDER_SCENE_MANY_ROBOTS)
# A world that requires every robot's max acceleration (ABI 1.5).
ladder_fixture(accel_world plugins scene_world.cc
               DEFINES FIXTURE_NAME="accel_world" FIXTURE_REQUIRES_ACCEL=1)
# Slow, hanging or exit()ing on purpose: the sweep's stop, wall-clock limit and exit() handling.
ladder_fixture(stubborn plugins stubborn_controller.cc)
# A world that names an exclusive resource (ABI 1.3) and fails a run that meets another holding it.
ladder_fixture(exclusive exclusive exclusive_world.cc)
# A plugin built against ABI 1.0 (its table ends at solver_solve): still usable.
ladder_fixture(abi_1_0 abi_1_0 raw_table_plugin.c DEFINES RAW_ABI_MAJOR=1
               RAW_STRUCT_SIZE=LADDER_PLUGIN_MIN_SIZE_V1_0)
# Libraries the loader must refuse, each in a folder of its own.
ladder_fixture(string_on_1_0 string_on_1_0 raw_table_plugin.c DEFINES RAW_ABI_MAJOR=1
               RAW_STRUCT_SIZE=LADDER_PLUGIN_MIN_SIZE_V1_0 RAW_STRING_PARAM=1)
ladder_fixture(other_abi abi_mismatch raw_table_plugin.c DEFINES RAW_ABI_MAJOR=2
               RAW_STRUCT_SIZE=0)
ladder_fixture(small_table small_table raw_table_plugin.c DEFINES RAW_ABI_MAJOR=1
               RAW_STRUCT_SIZE=24)
ladder_fixture(no_entry no_entry no_entry.c)
ladder_fixture(requires_no_scene requires_no_scene raw_table_plugin.c DEFINES RAW_ABI_MAJOR=1
               RAW_STRUCT_SIZE=0 RAW_SCENE_REQUIRES=LADDER_REQUIRES_MAX_ACCEL)
ladder_fixture(requires_unknown requires_unknown raw_table_plugin.c DEFINES RAW_ABI_MAJOR=1
               RAW_STRUCT_SIZE=0 RAW_SCENE_REQUIRES=0x80u RAW_SCENE_CONTROLLER=1)
ladder_fixture(clash_one clash go_to_goal_controller.cc DEFINES FIXTURE_NAME="same_name")
ladder_fixture(clash_two clash go_to_goal_controller.cc DEFINES FIXTURE_NAME="same_name")
ladder_fixture(shadow shadow go_to_goal_controller.cc)
# Build information (ABI 1.2): one compiled without optimisation and with assertions (the
# options come after the build type's -O2/-O3 -DNDEBUG, so they win), one whose hand-written 1.2
# table leaves build_flags 0 (unknown).
ladder_fixture(unoptimised unoptimised go_to_goal_controller.cc
               DEFINES FIXTURE_NAME="unoptimised" OPTIONS -O0 -UNDEBUG)
ladder_fixture(no_build_info no_build_info raw_table_plugin.c DEFINES RAW_ABI_MAJOR=1
               RAW_STRUCT_SIZE=0)
# Texts that are not UTF-8 (a 0xFF byte in the description, a cut sequence in a doc).
ladder_fixture(bad_utf8 bad_utf8 go_to_goal_controller.cc
               DEFINES FIXTURE_NAME="bad_utf8" FIXTURE_BAD_UTF8=1)
file(MAKE_DIRECTORY ${FIXTURE_ROOT}/not_elf)
file(WRITE ${FIXTURE_ROOT}/not_elf/garbage.so "this is not a shared library\n")
add_custom_target(ladder_test_fixtures DEPENDS ${LADDER_FIXTURE_TARGETS})
set(LADDER_FIXTURE_ROOT ${FIXTURE_ROOT} CACHE INTERNAL "Folder of the test-fixture plugins")

add_executable(engine_test
  config_test.cc
  crc32_test.cc
  exclusive_scheduler_test.cc
  experiment_test.cc
  instance_test.cc
  plugin_registry_test.cc
  pose_query_test.cc
  record_filter_test.cc
  scene_config_test.cc
  scene_geometry_test.cc
  scene_templates_test.cc
  scene_test.cc
  sha256_test.cc
  sweep_runner_test.cc
  simulation_test.cc
  sweep_test.cc
  text_test.cc)
target_link_libraries(engine_test PRIVATE ladder_testing)
target_compile_definitions(engine_test PRIVATE LADDER_FIXTURE_ROOT="${FIXTURE_ROOT}")
add_dependencies(engine_test ladder_test_fixtures)
gtest_discover_tests(engine_test)
