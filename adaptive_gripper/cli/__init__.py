"""The ``adaptive-gripper`` command line: one module per subcommand."""
