# pgff_add_module(NAME <name> SOURCES <files...> [DEPS <targets...>] [PRIVATE_DEPS <targets...>])
# One static library per module, target pgff_<name>, alias pgff::<name>, warnings on.
function(pgff_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                           -Wold-style-cast -Wcast-align -Woverloaded-virtual)
  if(PGFF_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

function(pgff_add_module)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  set(target pgff_${ARG_NAME})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(pgff::${ARG_NAME} ALIAS ${target})
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
  target_link_libraries(${target} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  pgff_set_warnings(${target})
endfunction()

# pgff_add_test(NAME <name> SOURCES <files...> DEPS <targets...> [LABELS <labels...>])
function(pgff_add_test)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_DEPS} pgff_test_support GTest::gtest_main GTest::gmock)
  pgff_set_warnings(${ARG_NAME})
  include(GoogleTest)
  set(labels unit)
  if(ARG_LABELS)
    set(labels ${ARG_LABELS})
  endif()
  gtest_discover_tests(${ARG_NAME}
    PROPERTIES LABELS "${labels}"
               ENVIRONMENT "PGFF_SHARED_DATA_DIR=${PGFF_SHARED_DATA_DIR}"
    DISCOVERY_TIMEOUT 60)
endfunction()
