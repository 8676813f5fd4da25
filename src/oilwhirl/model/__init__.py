"""The case: parameters (one description per field), case files, units, studies."""
