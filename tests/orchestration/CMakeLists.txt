designate_test(orchestration_test
  SOURCES designation_test.cc ports_test.cc refine_verdict_test.cc session_test.cc approach_test.cc reach_view_test.cc
  DEPS designate_orchestration designate_robot_model)
