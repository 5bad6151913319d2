"""The `khepmj` command: one module per subcommand, each thin over the Python API."""
