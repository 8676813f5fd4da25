"""Figures (drawing only), the paper's report and its documents."""
