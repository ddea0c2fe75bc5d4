# auvplan::report: a run's files (summary.json, trajectory.csv, plans.csv, events.jsonl, ...).
add_library(auvplan_report
  RunOutput.cpp)
add_library(auvplan::report ALIAS auvplan_report)
auvplan_layout(auvplan_report PRIVATE common environment fish coverage dynamics global local scenario verify sim report)
target_link_libraries(auvplan_report
  PUBLIC auvplan_sim nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt)
