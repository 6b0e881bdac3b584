# Campaigns on real cluster software, started and stopped by the test itself: a single-node
# Slurm (Debian's slurm-wlm and munge). Labelled `cluster`: the sanitizer runs leave it out (it
# tests the scripts and the daemons, not our memory).
add_test(NAME slurm_campaign
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_campaign_test.sh $<TARGET_FILE:hstsim> ${PROJECT_SOURCE_DIR})
# Exit 77: this machine cannot run slurmd (no cgroup file system, as in a bare chroot): skipped.
set_tests_properties(slurm_campaign PROPERTIES LABELS cluster TIMEOUT 300 SKIP_RETURN_CODE 77)
# hstsim tune --slurm: every evaluation a job array on the same single-node Slurm.
add_test(NAME slurm_tune
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_tune_test.sh $<TARGET_FILE:hstsim> ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_tune PROPERTIES LABELS cluster TIMEOUT 300 SKIP_RETURN_CODE 77)
