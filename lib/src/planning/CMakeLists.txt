find_package(Threads REQUIRED)
dcgplan_module(planning SOURCES planner.cpp target_sampler.cpp DEPENDS dcgplan::control Threads::Threads)
