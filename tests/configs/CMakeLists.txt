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

# The transfer pair chained: the final-task run takes its options from the
# pre-training config's smoke run (transfer_final.toml leaves `from` empty).
set_tests_properties(config.smoke.transfer_pretrain PROPERTIES FIXTURES_SETUP transfer_pretrain)
add_test(NAME config.smoke.transfer_final_from_pretrain
         COMMAND ho2_cli train ${PROJECT_SOURCE_DIR}/configs/transfer_final.toml
                 --out ${CMAKE_CURRENT_BINARY_DIR}/smoke/transfer_final_from_pretrain
                 --set "transfer.from=\"${CMAKE_CURRENT_BINARY_DIR}/smoke/transfer_pretrain\""
                 --set transfer.fine_tune=false
                 --set runner.mode=sync --set runner.env_steps=300 --set runner.min_replay=100
                 --set runner.batch_size=4 --set runner.eval_every=300 --set runner.eval_episodes=1
                 --set runner.checkpoint_every=300 --set runner.log_every=100
                 --set runner.replay_capacity=20000 --set runner.learner_threads=1)
set_tests_properties(config.smoke.transfer_final_from_pretrain PROPERTIES LABELS config TIMEOUT 600
                     FIXTURES_REQUIRED transfer_pretrain)
