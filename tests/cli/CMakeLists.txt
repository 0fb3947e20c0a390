# The ho2 program as a user runs it: exit codes and messages.
add_test(NAME cli.commands COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_commands.sh $<TARGET_FILE:ho2_cli>
                                   ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.commands PROPERTIES LABELS cli)
