find_package(GTest REQUIRED)
find_package(Threads REQUIRED)
include(GoogleTest)

# shared test helpers: a listener that fails any test during which the logger (or, in tests
# that link the simulator, MuJoCo) warned; the command runner; a fake robot without a simulator
add_library(librarian_test_support STATIC support/warning_guard.cpp support/run_command.cpp support/test_main.cpp
            support/fake_robot.cpp support/fake_rdt_sensor.cpp)
target_include_directories(librarian_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(librarian_test_support PUBLIC GTest::gtest GTest::gmock spdlog::spdlog librarian_hal
                      librarian_kinematics librarian_drivers opencv_imgproc Threads::Threads)
target_compile_definitions(librarian_test_support PUBLIC
  LIBRARIAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LIBRARIAN_BINARY="$<TARGET_FILE:librarian>")
add_library(librarian_test_mujoco_hook OBJECT support/mujoco_warning_hook.cpp)
target_include_directories(librarian_test_mujoco_hook PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(librarian_test_mujoco_hook PUBLIC mujoco::mujoco GTest::gtest)

# librarian_add_test(module name LIBS ... [NO_SIMULATOR]): tests/<module>/<name>_test.cpp. With
# NO_SIMULATOR the test links neither MuJoCo nor the scene generator (the task layer's tests).
function(librarian_add_test module name)
  cmake_parse_arguments(ARG "NO_SIMULATOR" "" "LIBS;LABELS" ${ARGN})
  set(target ${module}_${name}_test)
  add_executable(${target} ${module}/${name}_test.cpp)
  target_link_libraries(${target} PRIVATE librarian_test_support ${ARG_LIBS})
  if(NOT ARG_NO_SIMULATOR)
    target_sources(${target} PRIVATE $<TARGET_OBJECTS:librarian_test_mujoco_hook>)
    target_link_libraries(${target} PRIVATE mujoco::mujoco librarian_scene)
  endif()
  target_compile_options(${target} PRIVATE ${LIBRARIAN_WARNINGS})
  add_dependencies(${target} librarian)
  # one label per test: gtest_discover_tests writes PROPERTIES as key-value pairs, so a list of
  # labels comes apart ("LABELS app slow" set only "app"); `ctest -L` takes a regex, so both
  # `-L app` and `-L slow` select "app_slow"
  set(label ${module})
  if(ARG_LABELS)
    string(JOIN "_" label ${module} ${ARG_LABELS})
  endif()
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label})
endfunction()

librarian_add_test(common yaml_fields LIBS librarian_common)
librarian_add_test(common atomic_file LIBS librarian_common)
librarian_add_test(common units LIBS librarian_common)
librarian_add_test(common seed_streams LIBS librarian_common)
librarian_add_test(kinematics arm_model LIBS librarian_kinematics librarian_common)
librarian_add_test(kinematics inverse_kinematics LIBS librarian_kinematics)
librarian_add_test(kinematics mujoco_agreement LIBS librarian_kinematics librarian_sim)
librarian_add_test(hal hardware_component LIBS librarian_hal)
librarian_add_test(hal robot LIBS librarian_hal)
librarian_add_test(hal command_checks LIBS librarian_hal)
librarian_add_test(hal camera_calibration LIBS librarian_hal)
librarian_add_test(hal calibration_io LIBS librarian_hal librarian_common)
librarian_add_test(messages lcm_codec LIBS librarian_messages NO_SIMULATOR)
librarian_add_test(batch results_file LIBS librarian_batch librarian_common NO_SIMULATOR)
librarian_add_test(batch shard LIBS librarian_batch librarian_common NO_SIMULATOR)
librarian_add_test(batch process_pool LIBS librarian_batch librarian_common NO_SIMULATOR)
librarian_add_test(batch statistics LIBS librarian_batch librarian_common NO_SIMULATOR)
librarian_add_test(batch summary LIBS librarian_batch librarian_common NO_SIMULATOR)
librarian_add_test(batch bench_figures LIBS librarian_batch librarian_common NO_SIMULATOR)
librarian_add_test(bridge lcm_link LIBS librarian_bridge NO_SIMULATOR)
librarian_add_test(bridge conversions LIBS librarian_bridge NO_SIMULATOR)
librarian_add_test(bridge lcm_robot LIBS librarian_bridge librarian_kinematics NO_SIMULATOR)
librarian_add_test(bridge robot_server LIBS librarian_bridge librarian_kinematics NO_SIMULATOR)
librarian_add_test(bridge backend_contract LIBS librarian_bridge librarian_sim librarian_tasks)
librarian_add_test(drivers rdt_protocol LIBS librarian_drivers NO_SIMULATOR)
librarian_add_test(drivers rdt_force_torque_sensor LIBS librarian_drivers librarian_common NO_SIMULATOR)
librarian_add_test(drivers video_capture_stereo_camera LIBS librarian_drivers librarian_common opencv_videoio NO_SIMULATOR)
librarian_add_test(examples rdt_check LIBS librarian_drivers NO_SIMULATOR)
target_compile_definitions(examples_rdt_check_test PRIVATE RDT_CHECK_BINARY="$<TARGET_FILE:rdt_check>")
add_dependencies(examples_rdt_check_test rdt_check)
librarian_add_test(scene scene_description LIBS librarian_scene librarian_common)
librarian_add_test(scene mjcf_writer LIBS librarian_scene librarian_sim)
librarian_add_test(sim model LIBS librarian_sim librarian_common)
librarian_add_test(sim gl_context LIBS librarian_sim)
librarian_add_test(sim renderer LIBS librarian_sim)
librarian_add_test(sim robot_world LIBS librarian_sim)
librarian_add_test(sim shadow LIBS librarian_sim librarian_tasks)
librarian_add_test(sim sim_backend LIBS librarian_sim librarian_controllers)
librarian_add_test(sim wrench_noise LIBS librarian_sim librarian_common)
librarian_add_test(sim camera_errors LIBS librarian_sim librarian_common opencv_imgproc)
librarian_add_test(sim odometry_errors LIBS librarian_sim librarian_common)
librarian_add_test(sim book_sleep LIBS librarian_sim librarian_common)
librarian_add_test(controllers control_loop LIBS librarian_controllers librarian_hal)
librarian_add_test(controllers joint_motion LIBS librarian_controllers librarian_sim)
librarian_add_test(controllers hybrid_control LIBS librarian_controllers librarian_common)
librarian_add_test(controllers redundancy LIBS librarian_controllers librarian_kinematics librarian_common)
librarian_add_test(controllers book_grasp LIBS librarian_controllers librarian_common)
librarian_add_test(controllers grasp_episode LIBS librarian_controllers librarian_common opencv_imgproc)
librarian_add_test(controllers grasp_limits LIBS librarian_controllers librarian_common)
librarian_add_test(controllers grasp_failure LIBS librarian_controllers)
librarian_add_test(controllers low_pass_filter LIBS librarian_controllers)
librarian_add_test(controllers wrench_processing LIBS librarian_controllers librarian_sim librarian_kinematics)
librarian_add_test(app cli LIBS librarian_app)
librarian_add_test(app common_options LIBS librarian_app librarian_sim librarian_common)
librarian_add_test(app grasp_recording LIBS librarian_app librarian_common opencv_imgcodecs opencv_videoio)
librarian_add_test(app render_command LIBS librarian_app librarian_kinematics librarian_hal librarian_scene nlohmann_json::nlohmann_json opencv_imgcodecs opencv_imgproc)
librarian_add_test(app plot LIBS librarian_app librarian_common opencv_imgcodecs opencv_imgproc)
librarian_add_test(app video_writer LIBS librarian_app librarian_common opencv_videoio opencv_imgproc)

# the robot description validates with the tools of its own ecosystem
add_test(NAME models.check_urdf COMMAND check_urdf ${PROJECT_SOURCE_DIR}/models/pa10.urdf)
add_test(NAME models.mujoco_testxml COMMAND mujoco-testxml ${PROJECT_SOURCE_DIR}/models/librarian_robot.xml)
set_tests_properties(models.check_urdf models.mujoco_testxml PROPERTIES LABELS models)
# mujoco-testxml exits 0 even when the model does not load: judge it by what it prints
set_tests_properties(models.mujoco_testxml PROPERTIES
  PASS_REGULAR_EXPRESSION "Comparison of original and saved model" FAIL_REGULAR_EXPRESSION "Error|error")

# the core builds without the simulator: no MuJoCo or GL header in it (DESIGN.md section 2)
add_test(NAME core.no_simulator_headers
  COMMAND sh -c "! grep -rlE '#include *[<\"](mujoco/|GL/|EGL/)' src/common src/lcc src/library src/kinematics src/hal src/scene controllers include/librarian/common include/librarian/lcc include/librarian/library include/librarian/kinematics include/librarian/hal include/librarian/scene include/librarian/controllers src/vision include/librarian/vision"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(core.no_simulator_headers PROPERTIES LABELS core)

# the task layer: its tests link it alone, without the simulator (NO_SIMULATOR)
set(LIBRARIAN_TASK_TESTS robot_session stereo_capture camera_motion catalog target_identification
    feature_calibration grasp_task shelf_reading reach_planning)
set(task_test_binaries)
foreach(name IN LISTS LIBRARIAN_TASK_TESTS)
  librarian_add_test(tasks ${name} NO_SIMULATOR LIBS librarian_tasks librarian_common)
  list(APPEND task_test_binaries $<TARGET_FILE:tasks_${name}_test>)
endforeach()
# the layer's link closure, from the targets' link properties
function(librarian_link_closure target out)
  set(seen ${${out}})
  get_target_property(type ${target} TYPE)
  set(properties INTERFACE_LINK_LIBRARIES)
  if(NOT type STREQUAL "INTERFACE_LIBRARY")
    list(APPEND properties LINK_LIBRARIES)
  endif()
  foreach(property IN LISTS properties)
    get_target_property(libraries ${target} ${property})
    if(NOT libraries)
      continue()
    endif()
    foreach(library IN LISTS libraries)
      string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" library "${library}")
      if(library IN_LIST seen)
        continue()
      endif()
      list(APPEND seen ${library})
      if(TARGET ${library})
        librarian_link_closure(${library} seen)
      endif()
    endforeach()
  endforeach()
  set(${out} ${seen} PARENT_SCOPE)
endfunction()
set(tasks_closure)
librarian_link_closure(librarian_tasks tasks_closure)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/tasks_link_closure.txt "${tasks_closure}")
add_test(NAME tasks.layering
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DCLOSURE_FILE=${CMAKE_CURRENT_BINARY_DIR}/tasks_link_closure.txt
          "-DBINARIES=${task_test_binaries}" -P ${CMAKE_CURRENT_SOURCE_DIR}/tasks/layering.cmake)
set_tests_properties(tasks.layering PROPERTIES LABELS tasks)

librarian_add_test(evaluation grasp_referee LIBS librarian_evaluation librarian_common)
librarian_add_test(evaluation grasp_benchmark LIBS librarian_evaluation librarian_common)
librarian_add_test(evaluation vision_evaluation LIBS librarian_evaluation librarian_common)
librarian_add_test(evaluation outside_view LIBS librarian_evaluation librarian_common)

# the house style: clang-format's layout, and functions of about a screen
add_test(NAME style.clang_format
  COMMAND ${CMAKE_COMMAND} -DCHECK=format -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/style/style.cmake)
add_test(NAME style.function_length
  COMMAND ${CMAKE_COMMAND} -DCHECK=function_length -DMAX_LINES=100 -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/style/style.cmake)
set_tests_properties(style.clang_format style.function_length PROPERTIES LABELS style)

# find_package(librarian) works from an install prefix
add_test(NAME package.find_package
  COMMAND ${CMAKE_COMMAND} -DBINARY_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/package
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_test -P ${CMAKE_CURRENT_SOURCE_DIR}/package/run_package_test.cmake)
set_tests_properties(package.find_package PROPERTIES LABELS package TIMEOUT 600)

librarian_add_test(lcc call_number LIBS librarian_lcc)
librarian_add_test(lcc shelf_key LIBS librarian_lcc)
librarian_add_test(lcc ocr_repair LIBS librarian_lcc)
librarian_add_test(app lcc_command LIBS librarian_app)
librarian_add_test(library library_description LIBS librarian_library)
librarian_add_test(library library_database LIBS librarian_library)
librarian_add_test(scene collection LIBS librarian_scene)
librarian_add_test(scene procedural_library LIBS librarian_scene)
librarian_add_test(scene label_art LIBS librarian_scene opencv_imgproc)
librarian_add_test(scene manifest LIBS librarian_scene)
librarian_add_test(sim scene_physics LIBS librarian_sim)
librarian_add_test(app scene_command LIBS librarian_app librarian_sim nlohmann_json::nlohmann_json)
librarian_add_test(sim scene_files LIBS librarian_sim librarian_controllers)

# a generated scene loads in MuJoCo's own tool, from disk, with its atlases and robot
add_test(NAME models.generated_scene_setup
  COMMAND librarian scene --scene ${PROJECT_SOURCE_DIR}/scenes/vision/dim_light.yaml --seed 5
          --out ${CMAKE_CURRENT_BINARY_DIR}/generated_scene)
add_test(NAME models.generated_scene_testxml COMMAND mujoco-testxml ${CMAKE_CURRENT_BINARY_DIR}/generated_scene/scene.xml)
set_tests_properties(models.generated_scene_setup PROPERTIES FIXTURES_SETUP generated_scene LABELS models)
set_tests_properties(models.generated_scene_testxml PROPERTIES FIXTURES_REQUIRED generated_scene LABELS models
  PASS_REGULAR_EXPRESSION "Comparison of original and saved model" FAIL_REGULAR_EXPRESSION "Error|error")
librarian_add_test(vision label_segmentation LIBS librarian_vision opencv_imgproc)
librarian_add_test(lcc catalog_index LIBS librarian_lcc)
librarian_add_test(lcc shelf_order LIBS librarian_lcc)
librarian_add_test(vision label_tracker LIBS librarian_vision opencv_imgproc)
librarian_add_test(vision glyph_shape LIBS librarian_vision opencv_imgproc)
librarian_add_test(vision label_reader LIBS librarian_vision librarian_scene opencv_imgproc)
librarian_add_test(vision ocr_engine LIBS librarian_vision librarian_scene opencv_imgproc)
librarian_add_test(vision plane_estimation LIBS librarian_vision librarian_hal opencv_imgproc)
librarian_add_test(vision spine_measurement LIBS librarian_vision opencv_imgproc NO_SIMULATOR)
librarian_add_test(vision vision_pipeline LIBS librarian_vision librarian_scene opencv_imgproc)
librarian_add_test(app read_command LIBS librarian_app librarian_vision librarian_scene nlohmann_json::nlohmann_json opencv_imgcodecs opencv_imgproc)
librarian_add_test(app grasp_command LIBS librarian_app librarian_common nlohmann_json::nlohmann_json opencv_imgcodecs opencv_videoio LABELS slow)
librarian_add_test(app batch_command LIBS librarian_app librarian_common nlohmann_json::nlohmann_json LABELS slow)
librarian_add_test(app report_command LIBS librarian_app librarian_common nlohmann_json::nlohmann_json opencv_imgcodecs)
librarian_add_test(app bench_command LIBS librarian_app librarian_common nlohmann_json::nlohmann_json LABELS slow)
librarian_add_test(app twin_command LIBS librarian_app librarian_common nlohmann_json::nlohmann_json LABELS slow)
librarian_add_test(app vision_command LIBS librarian_app nlohmann_json::nlohmann_json LABELS slow)
