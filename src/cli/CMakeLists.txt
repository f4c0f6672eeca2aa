# The one `pgff` binary (DESIGN.md section 4).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_eval.cc AND TARGET pgff_eval)  # TEMP guard while eval is written
add_executable(pgff
  main.cc cmd_config.cc cmd_demo.cc cmd_eval.cc cmd_not_built.cc)
target_link_libraries(pgff PRIVATE pgff::app pgff::eval CLI11::CLI11 nlohmann_json::nlohmann_json)
pgff_set_warnings(pgff)
endif()
