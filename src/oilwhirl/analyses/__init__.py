"""Analyses: verbs that take a case and return a result."""
