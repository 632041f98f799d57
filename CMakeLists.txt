cmake_minimum_required(VERSION 3.25)
project(librarian VERSION 0.1.0 LANGUAGES CXX)

# simulator and digital twin of the UJI librarian robot; see README.md and docs/design.md

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LIBRARIAN_WERROR "Treat compiler warnings as errors" ON)
option(LIBRARIAN_BUILD_TESTS "Build the tests" ON)
option(LIBRARIAN_BUILD_BENCHMARKS "Build the benchmarks" ON)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# every dependency is a Debian package (scripts/setup installs them)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs freetype features2d calib3d videoio)
find_package(PkgConfig REQUIRED)
pkg_check_modules(Tesseract REQUIRED IMPORTED_TARGET tesseract>=5)
# plots of episodes and batches (PLplot, drawn by its cairo memory device)
pkg_check_modules(PLplot REQUIRED IMPORTED_TARGET plplot-c++)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(mujoco 2.2 REQUIRED)

set(LIBRARIAN_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
if(LIBRARIAN_WERROR)
  list(APPEND LIBRARIAN_WARNINGS -Werror)
endif()

# files built into the program (robot models, default scene)
set(LIBRARIAN_EMBEDDED models/librarian_robot.xml models/pa10.urdf scenes/default.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${LIBRARIAN_EMBEDDED})
file(READ models/librarian_robot.xml ROBOT_MJCF)
file(READ models/pa10.urdf ARM_URDF)
file(READ scenes/default.yaml DEFAULT_SCENE)
configure_file(cmake/embedded_resources.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_resources.cpp @ONLY)

# librarian_add_library(name SOURCES ... PUBLIC_DEPS ... PRIVATE_DEPS ...)
function(librarian_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(librarian_${name} ${ARG_SOURCES})
  add_library(librarian::${name} ALIAS librarian_${name})
  target_include_directories(librarian_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(librarian_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  target_compile_options(librarian_${name} PRIVATE ${LIBRARIAN_WARNINGS})
  set_target_properties(librarian_${name} PROPERTIES EXPORT_NAME ${name})
  install(TARGETS librarian_${name} EXPORT librarianTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

# the core: no MuJoCo, no GL
librarian_add_library(common
  SOURCES src/common/yaml_fields.cpp src/common/atomic_file.cpp
          ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_resources.cpp
  PUBLIC_DEPS yaml-cpp)
librarian_add_library(lcc
  SOURCES src/lcc/call_number.cpp src/lcc/shelf_key.cpp src/lcc/shelf_order.cpp src/lcc/ocr_repair.cpp src/lcc/catalog_index.cpp)
find_package(SQLite3 REQUIRED)
librarian_add_library(library
  SOURCES src/library/library_description.cpp src/library/library_database.cpp
  PUBLIC_DEPS librarian_lcc librarian_common
  PRIVATE_DEPS SQLite::SQLite3)
librarian_add_library(kinematics
  SOURCES src/kinematics/arm_model.cpp src/kinematics/inverse_kinematics.cpp src/kinematics/librarian_arm.cpp
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS librarian_common ${urdfdom_LIBRARIES})
target_include_directories(librarian_kinematics SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
librarian_add_library(hal
  SOURCES src/hal/hardware_component.cpp src/hal/robot.cpp src/hal/camera_calibration.cpp src/hal/calibration_io.cpp
          src/hal/command_checks.cpp src/hal/stereo_camera.cpp
  PUBLIC_DEPS Eigen3::Eigen opencv_core yaml-cpp nlohmann_json::nlohmann_json
  PRIVATE_DEPS librarian_common)
# the LCM messages between the robot's processes: lcm/*.lcm, turned into C++ headers by lcm-gen
find_program(LCM_GEN lcm-gen REQUIRED)
find_library(LCM_LIBRARY lcm REQUIRED)
find_path(LCM_INCLUDE_DIR lcm/lcm-cpp.hpp REQUIRED)
set(LIBRARIAN_LCM_TYPES arm_status_t arm_command_t base_odometry_t base_twist_t laser_scan_t gripper_status_t
    gripper_command_t wrench_t stereo_image_t emergency_stop_t step_request_t camera_trigger_t camera_info_t)
set(lcm_out ${CMAKE_CURRENT_BINARY_DIR}/generated/lcm)
set(lcm_sources "")
set(lcm_headers "")
foreach(type ${LIBRARIAN_LCM_TYPES})
  list(APPEND lcm_sources ${CMAKE_CURRENT_SOURCE_DIR}/lcm/${type}.lcm)
  list(APPEND lcm_headers ${lcm_out}/librarian_msgs/${type}.hpp)
endforeach()
add_custom_command(OUTPUT ${lcm_headers}
  COMMAND ${LCM_GEN} --cpp --cpp-hpath ${lcm_out} ${lcm_sources}
  DEPENDS ${lcm_sources}
  COMMENT "lcm-gen: the messages' C++ types")
add_custom_target(librarian_messages_generated DEPENDS ${lcm_headers})
# installed with the generated headers, for a deployment's own processes on the wire
add_library(librarian_messages INTERFACE)
add_library(librarian::messages ALIAS librarian_messages)
add_dependencies(librarian_messages librarian_messages_generated)
target_include_directories(librarian_messages SYSTEM INTERFACE $<BUILD_INTERFACE:${lcm_out}> ${LCM_INCLUDE_DIR})
target_include_directories(librarian_messages INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(librarian_messages INTERFACE ${LCM_LIBRARY})
set_target_properties(librarian_messages PROPERTIES EXPORT_NAME messages)
install(TARGETS librarian_messages EXPORT librarianTargets)
install(DIRECTORY ${lcm_out}/librarian_msgs DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# device drivers for a deployment's hardware-side processes (no simulator)
librarian_add_library(drivers
  SOURCES src/drivers/rdt_protocol.cpp src/drivers/rdt_force_torque_sensor.cpp src/drivers/video_capture_stereo_camera.cpp
  PUBLIC_DEPS librarian_hal Eigen3::Eigen opencv_core opencv_videoio
  PRIVATE_DEPS librarian_common)
# the LCM link: the `lcm` backend (the client's end) and the robot server (the hardware
# side's, which the twin uses); no simulator
librarian_add_library(bridge
  SOURCES src/bridge/lcm_link.cpp src/bridge/conversions.cpp src/bridge/lcm_robot.cpp src/bridge/robot_server.cpp
  PUBLIC_DEPS librarian_hal librarian_messages librarian_drivers librarian_kinematics opencv_core
  PRIVATE_DEPS librarian_common spdlog::spdlog)
# batches of episodes: results files, shards, a pool of processes (no simulator)
librarian_add_library(batch
  SOURCES src/batch/results_file.cpp src/batch/shard.cpp src/batch/process_pool.cpp
          src/batch/statistics.cpp src/batch/summary.cpp src/batch/bench_figures.cpp
  PUBLIC_DEPS nlohmann_json::nlohmann_json
  PRIVATE_DEPS librarian_common spdlog::spdlog)
librarian_add_library(vision
  SOURCES src/vision/label_segmentation.cpp src/vision/ocr_engine.cpp src/vision/tesseract_engine.cpp
          src/vision/gocr_engine.cpp src/vision/label_reader.cpp src/vision/glyph_shape.cpp
          src/vision/label_tracker.cpp src/vision/vision_pipeline.cpp src/vision/plane_estimation.cpp
          src/vision/spine_measurement.cpp src/vision/reading_confidence.cpp
  PUBLIC_DEPS opencv_core librarian_lcc librarian_hal
  PRIVATE_DEPS librarian_common opencv_imgproc opencv_features2d PkgConfig::Tesseract OpenMP::OpenMP_CXX)
librarian_add_library(controllers
  SOURCES controllers/control_loop.cpp controllers/joint_motion.cpp controllers/low_pass_filter.cpp
          controllers/wrench_processing.cpp controllers/hybrid_control.cpp controllers/redundancy.cpp
          controllers/book_grasp.cpp controllers/grasp_episode.cpp controllers/grasp_limits.cpp controllers/grasp_failure.cpp
  PUBLIC_DEPS librarian_hal librarian_kinematics librarian_vision
  PRIVATE_DEPS librarian_common opencv_imgproc)
# the bookcase search and the base's navigation: decisions over views and maps (no simulator)
find_package(fmt REQUIRED)
librarian_add_library(search
  SOURCES src/search/bookcase_search.cpp src/search/occupancy_grid.cpp src/search/path_planner.cpp
          src/search/path_follower.cpp src/search/localization.cpp src/search/navigator.cpp
  PUBLIC_DEPS librarian_library librarian_lcc librarian_hal opencv_core nlohmann_json::nlohmann_json
  PRIVATE_DEPS librarian_common fmt::fmt spdlog::spdlog opencv_imgproc)
librarian_add_library(scene
  SOURCES src/scene/scene_description.cpp src/scene/mjcf_writer.cpp src/scene/collection.cpp
          src/scene/procedural_library.cpp src/scene/label_art.cpp src/scene/label_style.cpp src/scene/manifest.cpp
  PUBLIC_DEPS librarian_library librarian_lcc librarian_common opencv_core nlohmann_json::nlohmann_json
  PRIVATE_DEPS opencv_imgproc opencv_imgcodecs opencv_freetype)

# the simulation backend: MuJoCo and off-screen GL (OSMesa or EGL, loaded at run time)
librarian_add_library(sim
  SOURCES src/sim/model.cpp src/sim/gl_context.cpp src/sim/renderer.cpp src/sim/robot_world.cpp src/sim/sim_backend.cpp src/sim/mujoco_messages.cpp src/sim/wrench_noise.cpp
          src/sim/camera_errors.cpp src/sim/odometry_errors.cpp src/sim/book_sleep.cpp src/sim/shadow.cpp src/sim/people_walker.cpp
  PUBLIC_DEPS mujoco::mujoco librarian_hal librarian_scene librarian_kinematics opencv_core
  PRIVATE_DEPS librarian_common opencv_imgproc spdlog::spdlog ${CMAKE_DL_LIBS})

# the task layer: the episodes written once over the hardware interfaces (no simulator, no
# generator: tests/tasks checks its includes and its link closure)
librarian_add_library(tasks
  SOURCES src/tasks/robot_session.cpp src/tasks/stereo_capture.cpp src/tasks/camera_motion.cpp src/tasks/catalog.cpp
          src/tasks/target_identification.cpp src/tasks/feature_calibration.cpp src/tasks/grasp_task.cpp
          src/tasks/shelf_reading.cpp src/tasks/reach_planning.cpp src/tasks/base_motion.cpp
          src/tasks/robot_shelf_viewer.cpp src/tasks/fetch_task.cpp
  PUBLIC_DEPS librarian_search librarian_library librarian_controllers librarian_vision librarian_kinematics librarian_hal librarian_lcc
              nlohmann_json::nlohmann_json
  PRIVATE_DEPS librarian_common spdlog::spdlog fmt::fmt)

# the referee, on the simulator's side: set-ups and scores from the ground truth
librarian_add_library(evaluation
  SOURCES src/evaluation/grasp_referee.cpp src/evaluation/grasp_benchmark.cpp src/evaluation/vision_evaluation.cpp
          src/evaluation/outside_view.cpp src/evaluation/simulation_cost.cpp src/evaluation/fetch_referee.cpp
          src/evaluation/fetch_film.cpp
  PUBLIC_DEPS librarian_tasks librarian_sim librarian_scene nlohmann_json::nlohmann_json
  PRIVATE_DEPS librarian_common opencv_imgcodecs opencv_imgproc spdlog::spdlog)

# the command line: parses, calls the tasks and the referee, prints
librarian_add_library(app
  SOURCES src/app/cli.cpp src/app/common_options.cpp src/app/render_command.cpp src/app/lcc_command.cpp
          src/app/scene_command.cpp src/app/read_command.cpp src/app/vision_command.cpp src/app/grasp_command.cpp
          src/app/grasp_recording.cpp src/app/plot.cpp src/app/video_writer.cpp src/app/twin_command.cpp src/app/fetch_command.cpp
          src/app/batch_command.cpp src/app/report_command.cpp src/app/bench_command.cpp
  PUBLIC_DEPS CLI11::CLI11 opencv_core librarian_evaluation librarian_tasks
  PRIVATE_DEPS librarian_bridge librarian_batch librarian_sim librarian_vision librarian_lcc librarian_common opencv_imgcodecs opencv_imgproc opencv_videoio PkgConfig::PLplot
               spdlog::spdlog)
add_executable(librarian src/app/main.cpp)
target_link_libraries(librarian PRIVATE librarian_app)
target_compile_options(librarian PRIVATE ${LIBRARIAN_WARNINGS})
install(TARGETS librarian EXPORT librarianTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# small example programs of the drivers, for a deployment's checks
add_executable(rdt_check examples/rdt_check.cpp)
target_link_libraries(rdt_check PRIVATE librarian_drivers librarian_common CLI11::CLI11 spdlog::spdlog)
target_compile_options(rdt_check PRIVATE ${LIBRARIAN_WARNINGS})
set_target_properties(rdt_check PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/examples)

install(DIRECTORY include/librarian DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES models/librarian_robot.xml models/pa10.urdf DESTINATION ${CMAKE_INSTALL_DATADIR}/librarian/models)
install(DIRECTORY scenes DESTINATION ${CMAKE_INSTALL_DATADIR}/librarian)
install(EXPORT librarianTargets NAMESPACE librarian:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/librarian)
configure_package_config_file(cmake/librarianConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/librarianConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/librarian)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/librarianConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/librarianConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/librarianConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/librarian)

if(LIBRARIAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LIBRARIAN_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
