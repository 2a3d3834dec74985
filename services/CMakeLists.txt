# pls4d: the command-line tool (synth, eval, train, run); one file per subcommand.
add_subdirectory(common)  # pls4d::service_common, shared by the DDS services
add_subdirectory(scan_ingest)
add_subdirectory(ego_align)
add_subdirectory(pls4d)
add_subdirectory(volume_sampler)  # also pls4d::stage_messages, used by the three below
add_subdirectory(inference)
add_subdirectory(tracker)
add_subdirectory(metrics_sink)
