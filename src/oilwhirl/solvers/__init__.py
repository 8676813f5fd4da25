"""Solvers: the integrators (which know no physics), variational integration, the
continuation pieces and the reading of Floquet multipliers."""
