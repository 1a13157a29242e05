dcgplan_module(run
  SOURCES run.cpp independent_check.cpp diagnosis.cpp plan_record.cpp solution_check.cpp
  DEPENDS dcgplan::scenario dcgplan::control dcgplan::planning dcgplan::io dcgplan::verify dcgplan::crosscheck)
