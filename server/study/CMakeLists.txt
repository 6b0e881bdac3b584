# hstsim tune's optimizers: NLopt (Debian libnlopt-cxx-dev, its C++ API nlopt.hpp).
find_package(NLopt CONFIG REQUIRED)
# Counter-based random numbers: Random123's Philox (Debian librandom123-dev, header-only).
find_path(HSTSIM_RANDOM123_DIR Random123/philox.h REQUIRED DOC "Random123 headers (Debian package librandom123-dev)")

# The campaign runner without the renderer: the spec, the draws, the worker pool, results.csv,
# summary.json, worst/ and results.mat; the plots come in through BatchOptions::plots. The
# Python module (hstsim.batch) links this alone.
add_library(hstsim_campaign STATIC
  campaign.cpp
  campaign_directory.cpp
  campaign_flags.cpp
  campaign_spec.cpp
  campaign_summary.cpp
  campaign_table.cpp
  counter_rng.cpp
  distribution.cpp
  results_file.cpp
  results_mat.cpp
  results_table.cpp
  sample_runner.cpp
  sample_scheduler.cpp
  scenario_path.cpp
)
target_include_directories(hstsim_campaign PRIVATE ${HSTSIM_RANDOM123_DIR})
target_link_libraries(hstsim_campaign PUBLIC hstsim_codec Threads::Threads PRIVATE hstsim_version hstsim_warnings)

# The campaign's plots and hstsim tune, over the runner and the renderer (hstsim batch, tune).
add_library(hstsim_study STATIC
  campaign_plots.cpp
  slurm_array.cpp
  tune_directory.cpp
  tune_evaluation.cpp
  tune_optimizer.cpp
  tune_plan.cpp
  tune_plots.cpp
  tune_spec.cpp
)
target_include_directories(hstsim_study PRIVATE ${HSTSIM_RANDOM123_DIR})
# Boost.Process (header-only) starts sbatch and scancel in slurm_array.cpp.
target_link_libraries(hstsim_study PUBLIC hstsim_campaign hstsim_render
                      PRIVATE NLopt::nlopt Boost::headers hstsim_version hstsim_warnings)
