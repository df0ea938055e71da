# imb_experiments: the experiment harness over the trainer's run folders:
# `imb eval`, `imb sweep` (local and Slurm), `imb report` and the run-folder reader.
add_library(imb_experiments STATIC
  experiment_commands.cpp
  eval_command.cpp
  report_command.cpp
  report_head_to_head.cpp
  report_checkpoints.cpp
  report_per_seed.cpp
  report_plant.cpp
  report_plots.cpp
  run_folder.cpp
  run_set.cpp
  slurm_backend.cpp
  sweep_command.cpp
  sweep_plan.cpp)
target_compile_options(imb_experiments PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(imb_experiments PUBLIC imb_train imb_blob imb_common CLI11::CLI11
                      nlohmann_json::nlohmann_json)
# Same flags as the trainer it was split from, so its numbers stay bit for bit.
target_compile_options(imb_experiments PRIVATE $<$<CONFIG:Release>:-O3>)
