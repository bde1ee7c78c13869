# Every folder below is one plugin: its own target, README and tests. Adding one touches nothing
# outside its folder except the line here that includes it.
add_subdirectory(controllers/alg1)
add_subdirectory(controllers/alg2)
add_subdirectory(controllers/alg3)
add_subdirectory(controllers/goal_seeker)
add_subdirectory(controllers/guided)
add_subdirectory(controllers/pacer)
add_subdirectory(worlds/ideal_spring)
add_subdirectory(worlds/spring_damper)
add_subdirectory(worlds/hardware)
add_subdirectory(solvers/chen_optimal)
add_subdirectory(solvers/collocation)
add_subdirectory(solvers/ompl_planner)
