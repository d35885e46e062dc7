designate_test(config_test SOURCES config_node_test.cc DEPS designate_config)
