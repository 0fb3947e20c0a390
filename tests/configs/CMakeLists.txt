# Every experiment in configs/ validates, and a short run of each (a few hundred
# steps, tiny batches) goes through the whole runtime.
file(GLOB experiment_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/configs/*.toml)
foreach(file ${experiment_files})
  get_filename_component(name ${file} NAME_WE)
  add_test(NAME config.check.${name} COMMAND ho2_cli check -q ${file})
  add_test(NAME config.smoke.${name}
           COMMAND ho2_cli train ${file} --out ${CMAKE_CURRENT_BINARY_DIR}/smoke/${name}
                   --set runner.mode=sync --set runner.env_steps=300 --set runner.min_replay=100
                   --set runner.batch_size=4 --set runner.eval_every=300 --set runner.eval_episodes=1
                   --set runner.checkpoint_every=300 --set runner.log_every=100
                   --set runner.replay_capacity=20000 --set runner.learner_threads=1)
  set_tests_properties(config.check.${name} PROPERTIES LABELS config)
  set_tests_properties(config.smoke.${name} PROPERTIES LABELS config TIMEOUT 600)
endforeach()
