# auvplan::campaign: the seeded random scenario generator and the campaign engine (the rows and
# their statistics, the campaign directory, a run's summary into a row, the process pool, merge,
# the shard of a Slurm job-array task).
add_library(auvplan_campaign
  CampaignDirectory.cpp
  CampaignMerge.cpp
  CampaignRunner.cpp
  CampaignStatistics.cpp
  RunSummary.cpp
  ScenarioGenerator.cpp
  SlurmArray.cpp)
add_library(auvplan::campaign ALIAS auvplan_campaign)
auvplan_layout(auvplan_campaign PRIVATE common environment fish coverage dynamics global local planners scenario verify sim report campaign)
target_link_libraries(auvplan_campaign
  PUBLIC auvplan_scenario auvplan_report nlohmann_json::nlohmann_json
  PRIVATE auvplan_planners yaml-cpp fmt::fmt Boost::boost)
