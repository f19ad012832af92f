add_executable(smd
  smd/main.cc
  smd/basis_command.cc
  smd/data_command.cc
  smd/body_command.cc
  smd/dataset_body.cc
  smd/train_command.cc
  smd/generate_command.cc
  smd/eval_command.cc
  smd/eval_motion_command.cc
  smd/eval_motion_report.cc
  smd/eval_denoise_command.cc
  smd/train_evaluator_command.cc
  smd/model_command.cc
  smd/capture_sources.cc
)
target_link_libraries(smd PRIVATE smd_core CLI11::CLI11)
