"""One module a ``penaltyzoo`` command: ``add_arguments(parser)`` declares its options and
``run(args)`` carries it out, returning the exit code.  :mod:`penaltyzoo.cli.main` imports a
command's module only when that command runs, so each command loads only what it needs."""
