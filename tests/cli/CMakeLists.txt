# ---- cli ----
softcut_add_test(cli_tests
  SOURCES cli_test.cpp run_command_test.cpp
  LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(cli_tests PRIVATE SOFTCUT_CLI="$<TARGET_FILE:softcut>")
add_dependencies(cli_tests softcut)
