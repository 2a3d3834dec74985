# common first: pls4d::service_common and pls4d::stage_messages, which the services below link.
add_subdirectory(common)
add_subdirectory(scan_ingest)
add_subdirectory(ego_align)
add_subdirectory(pls4d)  # the command-line tool (synth, eval, train, run); one file per subcommand
add_subdirectory(volume_sampler)
add_subdirectory(inference)
add_subdirectory(tracker)
add_subdirectory(metrics_sink)
add_subdirectory(public_output)  # the ROS 2-shaped output for other software
