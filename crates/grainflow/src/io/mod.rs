//! Outputs: atomic files, time series, snapshots for ParaView and OVITO, checkpoints, plots.
