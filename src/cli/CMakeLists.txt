# The one `pgff` binary (DESIGN.md section 4).
add_executable(pgff
  main.cc cmd_config.cc cmd_demo.cc cmd_eval.cc cmd_inspect.cc cmd_run.cc cmd_simulate.cc loader_flags.cc
  cmd_eval_run.cc cmd_render.cc cmd_report.cc)
target_link_libraries(pgff PRIVATE pgff::app pgff::results pgff::eval pgff::loaders pgff::sim pgff::odometry pgff::pipeline CLI11::CLI11 TBB::tbb
                                   nlohmann_json::nlohmann_json pgff::render)
pgff_set_warnings(pgff)
set_target_properties(pgff PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# `pgff bench` (issue 9): the experiment suite; its runner and tables are the experiments module's.
target_sources(pgff PRIVATE cmd_bench.cc)
target_link_libraries(pgff PRIVATE pgff::experiments)

# `pgff batch` (issue 24): many logs locally or on Slurm; the batch module does the work.
target_sources(pgff PRIVATE cmd_batch.cc)
target_link_libraries(pgff PRIVATE pgff::batch)
# `pgff merge` (issue 24): multi-session maps; the merge module does the work.
target_sources(pgff PRIVATE cmd_merge.cc)
target_link_libraries(pgff PRIVATE pgff::merge)
# `pgff view` (issue 23): the viewer when it is built (PGFF_BUILD_VIEWER), else a command that says so.
target_sources(pgff PRIVATE cmd_view.cc)
if(TARGET pgff::viewer)
  target_sources(pgff PRIVATE view_input.cc)
  target_link_libraries(pgff PRIVATE pgff::viewer)
  target_compile_definitions(pgff PRIVATE PGFF_HAVE_VIEWER)
endif()
