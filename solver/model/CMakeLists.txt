# The model: grains, the coupled time step and its stages, the initial packing, frames of the
# state, snapshots for checkpoints.
grt_add_layer(grt_model FOLDER solver/model
  SOURCES contact_problem.cpp contact_stage.cpp device_info.cpp frame_sampler.cpp gas_stage.cpp grain_placement.cpp
          initial_packing.cpp phase_timer.cpp simulation.cpp simulation_checkpoint.cpp time_step_control.cpp
  USES grt_kernels grt_pressure grt_scene grt_io)
add_library(grt::model ALIAS grt_model)
