# imb_train: the DDPG / IMB-DDPG trainer for any registered plant (tools/plants/), its run folder, and the
# `imb train` command.
add_library(imb_train STATIC
  blob_eval.cpp
  config_checks.cpp
  config_request.cpp
  ddpg.cpp
  export_blob.cpp
  mlp.cpp
  replay_buffer.cpp
  run_folder_format.cpp
  run_output.cpp
  run_staging.cpp
  train_commands.cpp
  train_config.cpp
  train_run.cpp
  trainer.cpp
  trainer_gate.cpp
  train_plant.cpp
  variants.cpp
  ve_bound.cpp
  ve_choose.cpp
  ve_commands.cpp
  ve_ensemble.cpp
  ve_fit.cpp
  ve_fit_data.cpp
  ve_linearise.cpp
  ve_log.cpp
  virtual_env.cpp
  worker_pool.cpp)
target_compile_options(imb_train PRIVATE ${IMBRT_WARNINGS})
# The trainer's kernels are the hot path of every run: optimise them fully.
target_compile_options(imb_train PRIVATE $<$<CONFIG:Release>:-O3>)
find_package(Threads REQUIRED)
target_link_libraries(imb_train PUBLIC Threads::Threads imbrt_core imb_blob imb_common CLI11::CLI11 nlohmann_json::nlohmann_json
                      PkgConfig::TOMLPP)
