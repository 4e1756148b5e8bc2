"""The array layouts the kernels share with their callers: plain integers, no code.

A case's constants travel as one row of a float64 array ``p`` (cases, N_CONSTANTS), its
summary measures as one row of ``summary`` (cases, N_SUMMARY), its fate as a status code.
The row of ``p`` is built by ``flexmech.solve.linkages.kernel_constants``; the summary
columns are read by ``flexmech.studies.sweep``. Units are SI.
"""

from __future__ import annotations

#: Columns of a row of the constants array ``p``:
#: L2 crank length [m], L3 coupler length [m], omega2 crank speed [rad/s], m = M3/n the
#: lumped mass [kg], M4 the slider mass [kg], EI [N m^2], l = L3/(2n) half the mass
#: spacing [m], sigma = (h/2)/I the stress per bending moment [1/m^3], bound the |v| at
#: which a case is stopped as diverged [m], alpha and beta of Rayleigh damping [1/s], [s].
P_L2, P_L3, P_OMEGA2, P_M, P_M4, P_EI, P_L, P_SIGMA, P_BOUND, P_ALPHA, P_BETA = range(11)
N_CONSTANTS = 11

#: Columns of the per-case summary of a summary-only run: peak |midpoint v| [m], RMS of
#: the midpoint v over the last revolution [m], peak |bending stress| [Pa] and its station
#: (1-based), peak |joint force| at A and at B [N]; with an elastic rocker
#: (``FOUR_BAR_ELASTIC``) the same four measures of the rocker's midpoint and stress
#: (``S_ROCKER``: its peak, RMS, peak stress, station) and the peak |joint force| at O4
#: [N]. Each link's four columns are in the order of ``S_PEAK_MID`` onwards.
S_PEAK_MID, S_RMS_MID, S_PEAK_STRESS, S_PEAK_STRESS_STATION, S_PEAK_FA, S_PEAK_FB = range(6)
S_ROCKER_PEAK_MID, S_ROCKER_RMS_MID, S_ROCKER_PEAK_STRESS, S_ROCKER_PEAK_STRESS_STATION = range(
    6, 10
)
S_PEAK_FO4 = 10
N_SUMMARY = 11

#: Status of a case: integrated to the end, or stopped because its state became
#: non-finite, Newton did not converge, or |v| grew beyond the bound.
OK, NONFINITE, NEWTON_FAILED, DIVERGED = 0, 1, 2, 3

#: The linkages the kernels know, by code (``flexmech.core.eom`` dispatches on it).
SLIDER_CRANK = 0
#: Not a linkage: the Mathieu equation (``flexmech.core.mathieu``), stepped by
#: ``generalized_alpha`` only, to check the stability charts' monodromy on a known chart.
MATHIEU = 1
#: The four-bar with an elastic coupler and a rigid rocker (``flexmech.core.four_bar``):
#: the slider-crank's coupler kernels on crank-angle tables of its own.
FOUR_BAR = 2
#: The four-bar with an elastic coupler and an elastic rocker
#: (``flexmech.core.four_bar.elastic``): its state holds the coupler's n3 deflections,
#: then the rocker's n4, and its constants (2B, N_CONSTANTS) the coupler's rows of
#: ``P_*``, then the rocker's in the same layout (its length in the place of L3, its
#: lumped mass, EI, half spacing, ...), whose ``P_SPLIT`` column, the crank's in the
#: coupler's rows, holds n3: each link's rows a contiguous block. n3 = 0 is a rigid
#: coupler (with the elastic rocker): its rows hold its mass M3 in ``P_M`` and its
#: moment of inertia about A in ``P_EI``.
FOUR_BAR_ELASTIC = 3
P_SPLIT = P_L2

#: The models of the elastic coupler, by code (``flexmech.solve.settings.MODELS`` by
#: name): the thesis model linearised in v, the thesis model with all its terms (eq.
#: 2.79), and the foreshortening model (the chord shortens as the coupler bends,
#: ``flexmech.core.slider_crank.foreshortening``).
MODEL_LINEAR, MODEL_NONLINEAR, MODEL_FORESHORTENING = 0, 1, 2
