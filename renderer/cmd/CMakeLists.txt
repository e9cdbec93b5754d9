# The mcrt-render executable: main dispatches to one command per file.
add_executable(mcrt-render
  bench_command.cpp
  canonical_command.cpp
  compare_command.cpp
  embree_bound.cpp
  main.cpp
  memory_budget.cpp
  output_targets.cpp
  render_command.cpp
  sampling_commands.cpp
)
target_include_directories(mcrt-render PRIVATE ${PROJECT_SOURCE_DIR}/renderer)
target_link_libraries(mcrt-render PRIVATE mcrt_render mcrt_samplers mcrt_scene mcrt_image)

mcrt_add_test(compare_command_test compare_command_test.cpp compare_command.cpp)
target_link_libraries(compare_command_test PRIVATE mcrt_image)
