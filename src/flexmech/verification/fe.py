"""Finite-element reference of the slider-crank: the coupler as geometrically exact beams.

Independent of the thesis model (``docs/model.md``) and of its kernels: the multibody code
Exudyn (optional dependency, extra ``fe``) integrates the same mechanism with

- the coupler as ``n_elements`` equal ANCF cable elements (``ObjectANCFCable2D``: cubic
  Hermite interpolation of position and slope, axial strain |r'| - 1 and the exact
  curvature, Euler-Bernoulli without rotary inertia), with the case's EI, rho A and EA;
  nothing is linearised, so the foreshortening of the chord, ½ ∫ v'² dx, the axial
  stretch and the true slider motion are all in;
- the crank as a rigid body about O whose angular velocity is held at omega2 by a
  velocity-level coordinate constraint (x and y of O held at 0), so theta2 = omega2 t;
- pin A: a revolute joint between the crank at (L2, 0) and the coupler's first node (its
  slope is free); pin B: a revolute joint between the last node and a point mass M4, whose
  Y is held at e (the slider's line, frictionless; e = 0 in-line); no gravity, no
  bending damping (``docs/conventions.md``, Section 2), the axial modes lightly damped
  (``AXIAL_DAMPING_RATIO``);
- the start of ``flexmech.simulate``: theta2 = 0, the coupler straight from A = (L2, 0)
  at theta3 = asin(e/L3), and every node moving as the rigid linkage does (v = dv/dt = 0
  in the coupler frame, 2.84, 2.85);
- Exudyn's generalized-alpha (Chung & Hulbert; index-3 constraints, Newton at every step)
  with a fixed step, a whole number of steps per output sample.

The midpoint deflection is measured as ``flexmech`` defines it: the distance of the
coupler's material midpoint (node ``n_elements/2``) from the line through the current A
and B, along j = k x (B - A)/|B - A|.

The four-bar (``FourBar``, ``docs/model.md``, Sections 11 and 13) puts a rocker at B in the
slider's place: rigid, a body turning about O4 with the inertia I4; elastic
(``rocker_n_masses`` >= 1), ``rocker_elements`` ANCF cables of its own section
(``FourBar.rocker_beam``) from O4 to B, the node at O4 held there (a pin to the ground, its
slope free), the node at B pinned to the coupler's last node, every node starting as the
rigid rocker turns; its midpoint deflection (``fe_midpoints``) is measured from the chord
O4 B along j4 = k x (B - O4)/|B - O4|, as ``rocker_midpoint_deflection``.
"""

from __future__ import annotations

import math

import exudyn as exu
import numpy as np
from exudyn import itemInterface as item

from ..errors import ParameterError, SolverError
from ..model.four_bar import FourBar
from ..model.mechanism import Mechanism
from . import reference

#: Spectral radius at infinite step of the generalized-alpha runs: little dissipation, but
#: below 1, as Exudyn's index-3 formulation needs.
RHO_INF = 0.95

#: Newton's tolerances on the residual: relative, and absolute on its L2 norm [N]. The axial
#: stiffness EA puts the norm's rounding floor near 5e-8 N (16 elements); the absolute one,
#: 1e-6 N against inertia loads of ~10 N, moves the example's midpoint history by 3e-9 of
#: its peak from a run at (1e-10, 1e-7).
NEWTON_TOLERANCES = (1e-8, 1e-6)

#: Damping ratio given to the coupler's first axial mode. The FE coupler is extensible and
#: starts unstretched under the slider's pull, so it rings axially at ~5e4 rad/s; that
#: ringing (3e-5 of the example's peak midpoint deflection) keeps its phase only at steps
#: far finer than the bending needs, and it is absent from the thesis model (inextensible).
#: Damped, the step study converges at order 2; the bending response moves by 3e-5 of its
#: peak.
AXIAL_DAMPING_RATIO = 0.05


def _axial_damping(beam: Mechanism, ratio: float) -> float:
    """Axial damping c of ``beam`` with c omega_a/(2 EA) = ratio in its bar mode omega_a =
    (pi/L) sqrt(E/rho), L its length (``beam.L3``)."""
    return 2.0 * ratio * beam.E * beam.A * beam.L3 / (np.pi * np.sqrt(beam.E / beam.rho))


def _cable(mbs, beam, n_elements, origin, velocity, c, s, omega, axial_damping_ratio):
    """Nodes of ``n_elements`` ANCF cables of ``beam`` (its L3, rho A, EI, EA), straight
    from ``origin`` at the angle (c, s), moving rigidly: the origin at ``velocity``, the
    chord (and the slope) turning at ``omega`` about it."""
    le = beam.L3 / n_elements
    (x0, y0), (u0, w0) = origin, velocity
    nodes = [
        mbs.AddNode(
            item.NodePoint2DSlope1(
                referenceCoordinates=[x0 + k * le * c, y0 + k * le * s, c, s],
                initialVelocities=[
                    u0 - omega * k * le * s,
                    w0 + omega * k * le * c,
                    -omega * s,
                    omega * c,
                ],
            )
        )
        for k in range(n_elements + 1)
    ]
    damping = _axial_damping(beam, axial_damping_ratio)
    for a, b in zip(nodes[:-1], nodes[1:]):
        mbs.AddObject(
            item.ObjectANCFCable2D(
                length=le,
                massPerLength=beam.rho * beam.A,
                bendingStiffness=beam.EI,
                axialStiffness=beam.E * beam.A,
                axialDamping=damping,
                nodeNumbers=[a, b],
            )
        )
    return nodes


def _build(mech: Mechanism, n_elements: int, axial_damping_ratio: float, rocker_elements: int):
    """The assembled system and its sensors of A, the coupler's midpoint and B, and for an
    elastic rocker of O4, its midpoint and B (its own end node)."""
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    L2, w = mech.L2, mech.omega2
    if isinstance(mech, FourBar):
        # The rigid four-bar at theta2 = 0, from the dense reference's own solution.
        theta3, omega3 = reference.four_bar_state(mech, 0.0)[:2]
        c3, s3 = math.cos(theta3), math.sin(theta3)
    else:
        # The rigid linkage at theta2 = 0 (docs/conventions.md): the coupler at theta3 =
        # asin(e/L3) from A = (L2, 0) to B on the slider's line Y = e; omega3 = -lam
        # omega2 / cos theta3 (2.19), and B moves along X at ds4/dt = L2 omega2 tan theta3.
        c3, s3 = math.cos(math.asin(mech.offset_ratio)), mech.offset_ratio
        omega3 = -mech.length_ratio * w / c3
    ground = mbs.AddNode(item.NodePointGround())
    fixed = mbs.AddMarker(item.MarkerNodeCoordinate(nodeNumber=ground, coordinate=0))

    def hold(node, coordinate, offset=0.0, velocity=False):
        """Constrain one coordinate of ``node`` (or its rate) to ``offset``."""
        m = mbs.AddMarker(item.MarkerNodeCoordinate(nodeNumber=node, coordinate=coordinate))
        mbs.AddObject(
            item.CoordinateConstraint(
                markerNumbers=[fixed, m], offset=offset, velocityLevel=velocity
            )
        )

    # The crank's mass and inertia do nothing: its motion is wholly prescribed.
    crank_node = mbs.AddNode(item.NodeRigidBody2D(initialVelocities=[0.0, 0.0, w]))
    crank = mbs.AddObject(
        item.ObjectRigidBody2D(nodeNumber=crank_node, mass=mech.M3, inertia=mech.M3 * L2**2)
    )
    hold(crank_node, 0)
    hold(crank_node, 1)
    hold(crank_node, 2, w, velocity=True)

    # The coupler from A = (L2, 0), which moves at L2 omega2 along Y (theta2 = 0); its chord
    # turns at omega3 about A, and so does the slope.
    nodes = _cable(
        mbs, mech, n_elements, (L2, 0.0), (0.0, L2 * w), c3, s3, omega3, axial_damping_ratio
    )
    pin_a = mbs.AddMarker(item.MarkerBodyPosition(bodyNumber=crank, localPosition=[L2, 0.0, 0.0]))
    mbs.AddObject(
        item.ObjectJointRevolute2D(
            markerNumbers=[pin_a, mbs.AddMarker(item.MarkerNodePosition(nodeNumber=nodes[0]))]
        )
    )
    end_b = mbs.AddMarker(item.MarkerNodePosition(nodeNumber=nodes[-1]))
    rocker_nodes = []
    if isinstance(mech, FourBar) and mech.rocker_elastic:
        # The elastic rocker: cables of its own section from O4 = (L1, 0) at theta4, turning
        # rigidly at omega4 about O4; the node at O4 held there (a pin: its slope is free),
        # the node at B pinned to the coupler's last node (both slopes free).
        L1 = mech.lengths[0]
        theta4, omega4 = reference.four_bar_state(mech, 0.0)[2:4]
        rocker_nodes = _cable(
            mbs,
            mech.rocker_beam(),
            rocker_elements,
            (L1, 0.0),
            (0.0, 0.0),
            math.cos(theta4),
            math.sin(theta4),
            omega4,
            axial_damping_ratio,
        )
        hold(rocker_nodes[0], 0)
        hold(rocker_nodes[0], 1)
        pin_b = mbs.AddMarker(item.MarkerNodePosition(nodeNumber=rocker_nodes[-1]))
        mbs.AddObject(item.ObjectJointRevolute2D(markerNumbers=[end_b, pin_b]))
    elif isinstance(mech, FourBar):
        # The rocker: a rigid body turning about its node, held at O4, with the inertia I4
        # about O4 (its mass there does nothing: the pivot carries it); B on it at L4.
        L1, L4 = mech.lengths[0], mech.lengths[3]
        theta4, omega4 = reference.four_bar_state(mech, 0.0)[2:4]
        rocker_node = mbs.AddNode(
            item.NodeRigidBody2D(
                referenceCoordinates=[L1, 0.0, theta4], initialVelocities=[0.0, 0.0, omega4]
            )
        )
        rocker = mbs.AddObject(
            item.ObjectRigidBody2D(nodeNumber=rocker_node, mass=mech.M4, inertia=mech.I4)
        )
        hold(rocker_node, 0)
        hold(rocker_node, 1)
        pin_b = mbs.AddMarker(item.MarkerBodyPosition(bodyNumber=rocker, localPosition=[L4, 0, 0]))
        mbs.AddObject(item.ObjectJointRevolute2D(markerNumbers=[end_b, pin_b]))
    else:
        slider = mbs.AddNode(
            item.NodePoint2D(
                referenceCoordinates=[L2 + mech.L3 * c3, mech.L3 * s3],
                initialVelocities=[L2 * w * s3 / c3, 0.0],
            )
        )
        mbs.AddObject(item.ObjectMassPoint2D(nodeNumber=slider, mass=mech.M4))
        mbs.AddObject(
            item.ObjectJointRevolute2D(
                markerNumbers=[end_b, mbs.AddMarker(item.MarkerNodePosition(nodeNumber=slider))]
            )
        )
        hold(slider, 1)
    watched = (nodes[0], nodes[n_elements // 2], nodes[-1])
    if rocker_nodes:
        watched += (rocker_nodes[0], rocker_nodes[rocker_elements // 2], rocker_nodes[-1])
    sensors = [
        mbs.AddSensor(
            item.SensorNode(
                nodeNumber=n,
                storeInternal=True,
                writeToFile=False,
                outputVariableType=exu.OutputVariableType.Position,
            )
        )
        for n in watched
    ]
    mbs.Assemble()
    return sc, mbs, sensors


def _deflection(a: np.ndarray, p: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance of the points p from the lines through a and b, along k x (b - a)/|b - a|."""
    chord = b - a
    i = chord / np.linalg.norm(chord, axis=1)[:, None]
    j = np.stack([-i[:, 1], i[:, 0]], axis=1)
    return np.sum((p - a) * j, axis=1)


def _run(
    mech: Mechanism,
    cycles: float,
    samples_per_cycle: int,
    n_elements: int,
    steps_per_cycle: int,
    rho_inf: float,
    axial_damping_ratio: float,
    rocker_elements: int,
) -> tuple[np.ndarray, list[np.ndarray]]:
    """The sample angles and the watched nodes' positions (X, Y) at them (``_build``)."""
    n_samples = round(cycles * samples_per_cycle)
    for name, n in (("n_elements", n_elements), ("rocker_elements", rocker_elements)):
        if n < 2 or n % 2:
            raise ParameterError(f"{name} = {n} is not allowed: it must be even, >= 2")
    if steps_per_cycle % samples_per_cycle or abs(n_samples - cycles * samples_per_cycle) > 1e-9:
        raise ParameterError(
            f"steps_per_cycle = {steps_per_cycle} and cycles = {cycles} are not allowed with "
            f"samples_per_cycle = {samples_per_cycle}: the samples must fall on steps"
        )
    if not 0.0 < rho_inf < 1.0:
        raise ParameterError(f"rho_inf = {rho_inf} is not allowed: it must lie in (0, 1)")
    if not axial_damping_ratio >= 0.0:
        raise ParameterError(
            f"axial_damping_ratio = {axial_damping_ratio} is not allowed: it must be >= 0"
        )
    # sc owns mbs: kept
    sc, mbs, sensors = _build(mech, n_elements, axial_damping_ratio, rocker_elements)
    stride = steps_per_cycle // samples_per_cycle
    n_steps = n_samples * stride
    h = mech.cycle_time / steps_per_cycle
    s = exu.SimulationSettings()
    ti = s.timeIntegration
    ti.numberOfSteps = n_steps
    ti.endTime = n_steps * h
    ti.adaptiveStep = False  # a fixed step, or the convergence study means nothing
    ti.verboseMode = 0
    ti.generalizedAlpha.spectralRadius = rho_inf
    ti.newton.relativeTolerance, ti.newton.absoluteTolerance = NEWTON_TOLERANCES
    s.solution.file.write = False
    s.solution.sensors.writePeriod = 0.5 * h  # every step: the samples are taken below
    s.show.computationTime = False
    s.linearSolver.solverType = exu.LinearSolverType.EigenSparse  # faster than dense here
    try:
        mbs.SolveDynamic(s)
    except exu.SolverError as failure:
        raise SolverError(f"the FE model failed: {failure}", 2, math.nan) from failure
    stored = [mbs.GetSensorStoredData(k)[::stride] for k in sensors]
    theta2 = np.linspace(0.0, 2.0 * np.pi * cycles, n_samples + 1)
    a = stored[0]
    if a.shape[0] != theta2.size or np.abs(a[:, 0] - theta2 / mech.omega2).max() > 1e-3 * h:
        raise SolverError("the FE model's stored steps are not the sample angles", 2, math.nan)
    return theta2, [x[:, 1:3] for x in stored]


def fe_midpoint(
    mech: Mechanism,
    cycles: float = 2.0,
    samples_per_cycle: int = 360,
    n_elements: int = 16,
    steps_per_cycle: int = 8640,
    rho_inf: float = RHO_INF,
    axial_damping_ratio: float = AXIAL_DAMPING_RATIO,
    rocker_elements: int = 16,
) -> tuple[np.ndarray, np.ndarray]:
    """Midpoint deflection history of the finite-element slider-crank from theta2 = 0.

    Parameters
    ----------
    mech : Mechanism
        The case (SI units): L2, L3, omega2, E, rho, b, h, M4 are used; ``n_masses`` and
        Rayleigh damping are not (the FE coupler is undamped). A ``FourBar`` puts its
        rocker at B: rigid, or with ``rocker_n_masses`` >= 1 elastic (``rocker_elements``
        cables of ``mech.rocker_beam()``'s section; ``rocker_n_masses`` itself is not used).
    cycles : float
        Crank revolutions [1]; ``cycles * samples_per_cycle`` must be a whole number.
    samples_per_cycle : int
        Output samples per revolution [1], as ``flexmech.Settings``.
    n_elements : int
        ANCF cable elements on the coupler [1], even (a node sits at the midpoint).
    steps_per_cycle : int
        Generalized-alpha steps per revolution [1], a multiple of ``samples_per_cycle``.
        The defaults (16, 8640) are within 1.5e-5 of the peak of the converged run on the
        thesis example (about 1 s for two revolutions).
    rho_inf : float
        Spectral radius at infinite step [1], in (0, 1).
    axial_damping_ratio : float
        Damping ratio of the coupler's first axial mode [1], >= 0 (see
        ``AXIAL_DAMPING_RATIO``); bending is undamped. An elastic rocker's first axial
        mode gets the same.
    rocker_elements : int
        ANCF cable elements on an elastic rocker [1], even (a node sits at its midpoint);
        not used otherwise.

    Returns
    -------
    theta2 : ndarray, shape (cycles * samples_per_cycle + 1,)
        Crank angle of each sample [rad], 0 .. 2 pi cycles (the angles of ``simulate``).
    v_mid : ndarray, shape (cycles * samples_per_cycle + 1,)
        Deflection of the coupler's midpoint from the chord AB along +j [m].

    Raises
    ------
    ParameterError
        If ``n_elements`` or ``rocker_elements`` is odd or < 2, the samples do not fall on
        steps, ``rho_inf`` is outside (0, 1) or ``axial_damping_ratio`` < 0.
    SolverError
        If Exudyn's Newton iterations failed (status 2, crank angle unknown: NaN).
    """
    theta2, (a, p, b, *_) = _run(
        mech,
        cycles,
        samples_per_cycle,
        n_elements,
        steps_per_cycle,
        rho_inf,
        axial_damping_ratio,
        rocker_elements,
    )
    return theta2, _deflection(a, p, b)


def fe_midpoints(
    mech: FourBar,
    cycles: float = 2.0,
    samples_per_cycle: int = 360,
    n_elements: int = 16,
    steps_per_cycle: int = 8640,
    rho_inf: float = RHO_INF,
    axial_damping_ratio: float = AXIAL_DAMPING_RATIO,
    rocker_elements: int = 16,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Midpoint deflection histories of the coupler and of the elastic rocker of the
    finite-element four-bar from theta2 = 0 (one run).

    Parameters
    ----------
    mech : FourBar
        The four-bar, its rocker elastic (``rocker_n_masses`` >= 1; the rocker's beam is
        ``mech.rocker_beam()``, its n4 not used here).
    cycles : float
        Crank revolutions [1].
    samples_per_cycle : int
        Stored samples per revolution [1].
    n_elements : int
        ANCF cable elements of the coupler (even) [1].
    steps_per_cycle : int
        Time steps per revolution, a multiple of ``samples_per_cycle`` [1].
    rho_inf : float
        Spectral radius at infinity of Exudyn's generalized-alpha [1].
    axial_damping_ratio : float
        Damping ratio given to each link's first axial mode [1], as ``fe_midpoint``.
    rocker_elements : int
        ANCF cable elements of the rocker (even) [1].

    Returns
    -------
    theta2 : ndarray, shape (cycles * samples_per_cycle + 1,)
        Crank angle of each sample [rad].
    v_mid : ndarray, shape (cycles * samples_per_cycle + 1,)
        Deflection of the coupler's midpoint from the chord AB along +j [m].
    w_mid : ndarray, shape (cycles * samples_per_cycle + 1,)
        Deflection of the rocker's midpoint from the chord O4 B along +j4 [m], as
        ``rocker_midpoint_deflection``.

    Raises
    ------
    ParameterError
        If ``mech`` is not a ``FourBar`` with an elastic rocker, or as ``fe_midpoint``.
    SolverError
        As ``fe_midpoint``.
    """
    if not (isinstance(mech, FourBar) and mech.rocker_elastic):
        raise ParameterError(
            "fe_midpoints needs a FourBar with an elastic rocker (rocker_n_masses >= 1); "
            "fe_midpoint gives the coupler's midpoint of any other linkage"
        )
    theta2, (a, p, b, o4, q, b4) = _run(
        mech,
        cycles,
        samples_per_cycle,
        n_elements,
        steps_per_cycle,
        rho_inf,
        axial_damping_ratio,
        rocker_elements,
    )
    return theta2, _deflection(a, p, b), _deflection(o4, q, b4)
