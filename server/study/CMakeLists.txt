# hstsim tune's optimizers: NLopt (Debian libnlopt-cxx-dev, its C++ API nlopt.hpp).
find_package(NLopt CONFIG REQUIRED)
# Counter-based random numbers: Random123's Philox (Debian librandom123-dev, header-only).
find_path(HSTSIM_RANDOM123_DIR Random123/philox.h REQUIRED DOC "Random123 headers (Debian package librandom123-dev)")

add_library(hstsim_study STATIC
  campaign.cpp
  campaign_directory.cpp
  campaign_plots.cpp
  campaign_spec.cpp
  campaign_summary.cpp
  campaign_table.cpp
  counter_rng.cpp
  distribution.cpp
  results_file.cpp
  results_mat.cpp
  results_table.cpp
  sample_runner.cpp
  text_file.cpp
  sample_scheduler.cpp
  scenario_path.cpp
  slurm_array.cpp
  tune_directory.cpp
  tune_evaluation.cpp
  tune_optimizer.cpp
  tune_plan.cpp
  tune_plots.cpp
  tune_spec.cpp
)
target_include_directories(hstsim_study PRIVATE ${HSTSIM_RANDOM123_DIR})
target_link_libraries(hstsim_study PUBLIC hstsim_codec hstsim_render Threads::Threads PRIVATE NLopt::nlopt hstsim_version hstsim_warnings)
