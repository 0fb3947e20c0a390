# Option analysis (HO2 paper, appendix A.1, Table 2, Figure 10): the statistics against hand-computed
# values, t-SNE on separated clusters, analysis.json round trips, and `ho2 analyze`
# (single runs and --compare) end to end on short point-mass runs.
ho2_add_test(NAME test_analysis
             SOURCES test_option_statistics.cpp test_silhouette.cpp test_tsne.cpp test_analysis_report.cpp
             LIBS nlohmann_json::nlohmann_json LABELS analysis)
add_dependencies(test_analysis mujoco options forward limited_switches mpo)

ho2_add_test(NAME test_analyze_command SOURCES test_analyze_command.cpp LIBS nlohmann_json::nlohmann_json LABELS analysis TIMEOUT 900)
if(TARGET test_analyze_command)
  target_compile_definitions(test_analyze_command PRIVATE HO2_CLI="$<TARGET_FILE:ho2_cli>")
  add_dependencies(test_analyze_command pointmass options forward mpo ho2_cli)
endif()
