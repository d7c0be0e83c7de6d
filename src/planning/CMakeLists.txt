eaae_module(planning SOURCES bspline_problem.cpp collision_checker.cpp keep_out_checker.cpp kinodynamic_planner.cpp local_planner.cpp planner_registry.cpp DEPS eaae_mapping PRIVATE_DEPS lbfgs::lbfgs)
