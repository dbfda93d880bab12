# The learning module: the exploration environment (issue 10); the trainer's replay, RND and loss
# join it in their own files. ROS-free.
add_library(las_learning
  src/learning/env_batch.cpp
  src/learning/explorable_region.cpp
  src/learning/exploration_env.cpp)
las_module(las_learning DEPENDS las_sim las_mapping las_encoding las_policy las_exploration
                        Threads::Threads)

install(TARGETS las_learning
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

las_add_gtest(learning_env_batch_test SOURCES test/learning/env_batch_test.cpp
              DEPENDS las_learning)


# The trainer (issue 12): prioritised replay (sum tree), n-step returns, RND statistics, the loss
# of eq. 9-10, the config and logs (las_learning_core, no simulator), Algorithm 1 on
# ExplorationEnv (las_trainer) and the train_policy tool.
add_library(las_learning_core src/learning/sum_tree.cpp src/learning/replay_buffer.cpp
                              src/learning/running_stats.cpp src/learning/trainer_config.cpp
                              src/learning/training_log.cpp src/learning/dqn_loss.cpp)
las_module(las_learning_core DEPENDS las_common yaml-cpp ${OpenCV_LIBS})
target_include_directories(las_learning_core SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

add_library(las_trainer src/learning/trainer.cpp src/learning/frontier_teacher.cpp
                        src/learning/baseline_agents.cpp)
las_module(las_trainer DEPENDS las_learning las_learning_core las_nn las_policy las_sim
                        las_exploration)
target_compile_definitions(las_trainer PRIVATE LAS_SOURCE_DIR="${LAS_REAL_SOURCE_DIR}")
# (The environment's test checks the frontier teacher on the guided card too, hence las_trainer.)
las_add_gtest(learning_exploration_env_test SOURCES test/learning/exploration_env_test.cpp
              DEPENDS las_trainer)

add_executable(train_policy src/tools/train_policy.cpp)
target_link_libraries(train_policy las_trainer)
las_strict_warnings(train_policy)
add_executable(compare_policies src/tools/compare_policies.cpp)
target_link_libraries(compare_policies las_trainer)
las_strict_warnings(compare_policies)

install(TARGETS las_learning_core las_trainer train_policy compare_policies
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

las_add_gtest(learning_sum_tree_test SOURCES test/learning/sum_tree_test.cpp
              DEPENDS las_learning_core)
las_add_gtest(learning_replay_buffer_test SOURCES test/learning/replay_buffer_test.cpp
              DEPENDS las_learning_core)
las_add_gtest(learning_running_stats_test SOURCES test/learning/running_stats_test.cpp
              DEPENDS las_learning_core)
las_add_gtest(learning_trainer_config_test SOURCES test/learning/trainer_config_test.cpp
              DEPENDS las_learning_core)
las_add_gtest(learning_dqn_loss_test SOURCES test/learning/dqn_loss_test.cpp
              DEPENDS las_learning_core)
las_add_gtest(learning_training_log_test SOURCES test/learning/training_log_test.cpp
              DEPENDS las_learning_core)
las_add_gtest(learning_trainer_test SOURCES test/learning/trainer_test.cpp DEPENDS las_trainer)
las_add_gtest(learning_baseline_agents_test SOURCES test/learning/baseline_agents_test.cpp
              DEPENDS las_trainer)

if(benchmark_FOUND)
  add_executable(replay_bench bench/replay_bench.cpp)
  target_link_libraries(replay_bench las_learning_core benchmark::benchmark)
  las_strict_warnings(replay_bench)
  install(TARGETS replay_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()

if(benchmark_FOUND)
  add_executable(learning_bench bench/learning_bench.cpp)
  target_link_libraries(learning_bench las_learning benchmark::benchmark)
  target_compile_definitions(learning_bench PRIVATE LAS_SOURCE_DIR="${LAS_REAL_SOURCE_DIR}")
  las_strict_warnings(learning_bench)
  install(TARGETS learning_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()
