# The ho2 program as a user runs it: exit codes and messages.
add_test(NAME cli.commands COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_commands.sh $<TARGET_FILE:ho2_cli>
                                   ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.commands PROPERTIES LABELS cli)

# `ho2 video`: PNG frames and the ffmpeg pipe of a quickstart checkpoint, and its errors.
add_test(NAME cli.video COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/video.sh $<TARGET_FILE:ho2_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.video PROPERTIES LABELS cli TIMEOUT 300)
