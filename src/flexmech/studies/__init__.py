"""Studies: the Chapter 3 grid, design sweeps, stability charts, steady state, validation."""
