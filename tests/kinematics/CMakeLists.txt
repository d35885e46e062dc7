designate_test(kinematics_test
  SOURCES goal_pose_test.cc arm_kinematics_test.cc ik_solver_test.cc planning_test.cc rig_pose_test.cc
          voxel_blocks_test.cc subproblems_test.cc closed_form_ik_test.cc path_timing_test.cc
  DEPS designate_kinematics designate_hardware designate_hardware_drivers fcl)
