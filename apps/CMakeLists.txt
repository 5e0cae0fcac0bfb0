# apps: thin executables.
