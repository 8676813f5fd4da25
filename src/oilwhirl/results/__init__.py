"""Results and what writes them: equality of results, files, atomic writes, output checks."""
