"""Independent implementations that check the kernels: the dense reference, Galerkin."""
