find_package(benchmark REQUIRED)

# not part of ctest: `cmake --build build --target bench` runs them
add_executable(librarian_bench foundation_benchmark.cpp bookcase_benchmark.cpp vision_benchmark.cpp)
target_link_libraries(librarian_bench PRIVATE librarian_sim librarian_kinematics librarian_vision librarian_evaluation librarian_app opencv_imgcodecs benchmark::benchmark)
target_compile_options(librarian_bench PRIVATE ${LIBRARIAN_WARNINGS})
target_compile_definitions(librarian_bench PRIVATE LIBRARIAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_custom_target(bench
  COMMAND librarian_bench --benchmark_counters_tabular=true
  DEPENDS librarian_bench
  USES_TERMINAL
  COMMENT "Running the benchmarks")

# which reading views and approaches the arm reaches on each shelf (kinematics only)
add_executable(reach_map reach_map.cpp)
target_link_libraries(reach_map PRIVATE librarian_evaluation librarian_kinematics)
target_compile_options(reach_map PRIVATE ${LIBRARIAN_WARNINGS})

# how well the spine's width is measured in the grasp's reading view (against the truth)
add_executable(spine_widths spine_widths.cpp)
target_link_libraries(spine_widths PRIVATE librarian_evaluation librarian_app librarian_vision)
target_compile_options(spine_widths PRIVATE ${LIBRARIAN_WARNINGS})
