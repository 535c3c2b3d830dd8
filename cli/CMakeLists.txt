# nashgrid: the CLI
