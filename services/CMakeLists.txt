# pls4d: the command-line tool (synth, eval, train, run); one file per subcommand.
add_subdirectory(common)  # pls4d::service_common, shared by the DDS services
add_subdirectory(scan_ingest)
add_subdirectory(ego_align)
add_subdirectory(pls4d)
