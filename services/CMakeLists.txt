# pls4d: the command-line tool (synth, eval, train, run); one file per subcommand.
add_subdirectory(pls4d)
