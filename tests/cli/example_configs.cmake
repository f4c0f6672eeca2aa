# examples/config stays current: each sensor preset (src/app/presets/NAME.yaml) has an
# examples/config/NAME.yaml that is exactly `pgff config dump --preset NAME` under its comment block, and
# every other file there loads. Included from tests/cli/CMakeLists.txt.
set(PGFF_EXAMPLE_CHECK ${CMAKE_CURRENT_SOURCE_DIR}/check_example_config.cmake)
file(GLOB pgff_preset_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/app/presets/*.yaml)
file(GLOB pgff_example_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/config/*.yaml)
set(pgff_preset_names "")
foreach(preset_file ${pgff_preset_files})
  get_filename_component(name ${preset_file} NAME_WE)
  list(APPEND pgff_preset_names ${name})
  # A preset without its example file fails here (the script cannot read the file).
  add_test(NAME cli.example_config_${name}
    COMMAND ${CMAKE_COMMAND} -DPGFF=$<TARGET_FILE:pgff> -DPRESET=${name}
            -DFILE=${PROJECT_SOURCE_DIR}/examples/config/${name}.yaml -P ${PGFF_EXAMPLE_CHECK})
  set_tests_properties(cli.example_config_${name} PROPERTIES LABELS "e2e")
endforeach()
foreach(example_file ${pgff_example_files})
  get_filename_component(name ${example_file} NAME_WE)
  if(NOT name IN_LIST pgff_preset_names)
    add_test(NAME cli.example_config_${name}_loads
      COMMAND ${CMAKE_COMMAND} -DPGFF=$<TARGET_FILE:pgff> -DFILE=${example_file} -P ${PGFF_EXAMPLE_CHECK})
    set_tests_properties(cli.example_config_${name}_loads PROPERTIES LABELS "e2e")
  endif()
endforeach()
# The check itself: a copy of hdl64.yaml with one value changed must be rejected.
add_test(NAME cli.example_config_drift_is_caught
  COMMAND ${CMAKE_COMMAND} -DPGFF=$<TARGET_FILE:pgff> -DPRESET=hdl64
          -DFILE=${PROJECT_SOURCE_DIR}/examples/config/hdl64.yaml -DDRIFT=ON
          -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR} -P ${PGFF_EXAMPLE_CHECK})
set_tests_properties(cli.example_config_drift_is_caught PROPERTIES LABELS "e2e")
