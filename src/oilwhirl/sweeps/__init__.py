"""Parameter studies at scale: execution on a local pool or Dask, the store."""
