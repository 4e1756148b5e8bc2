"""Drivers that run the kernels: settings in, arrays out; no xarray.

``settings`` (how a case is integrated), ``linkages`` (the linkages and their kernel
constants), ``drivers`` (one case, by integrator: ``METHODS``), ``batch`` (many cases,
summary only), ``floquet`` (monodromy and multipliers), ``shooting`` (periodic steady
state), ``warm`` (compile every kernel once).
"""
