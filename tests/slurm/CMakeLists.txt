# Campaigns on a cluster (issue 19): a real single-node Slurm (munge, slurmctld, slurmd started
# in a temporary directory by the script, and stopped) runs a campaign of 8 scenarios as a job
# array of 4 shards and a dependent merge (scripts/slurm-campaign.sh); the merged campaign must
# equal the same campaign run locally but for its wall times (tests/slurm/compare_campaigns.py).
# It fails when Slurm cannot start as root or with CI set; only a user without root outside CI
# skips it (77). Its own deadline (240 s for the jobs) is below the TIMEOUT so that it can stop
# the daemons; RUN_SERIAL: it wants the machine's cores. `ctest -L slurm` runs it alone.
add_test(NAME Slurm.CampaignJobArray
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_campaign_test.sh $<TARGET_FILE:auvplan> ${PROJECT_SOURCE_DIR})
set_tests_properties(Slurm.CampaignJobArray PROPERTIES
  TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS slurm RUN_SERIAL TRUE)
