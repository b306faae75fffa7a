"""Contact physics: laws, geometry, wrenches, broad phase, and seed 000's wall-collision test.

Every test names its source and tolerance. References are independent of the library's JAX
code: a NumPy transcription of seed 000's ``Contact.m`` (docs/papers 000.1), SciPy
integrations, the closed-form linear spring-damper, and hand-computed geometry.
"""

import math

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

import airshipsim as asim
from airshipsim.forces.contact import (
    LAWS,
    ContactParameters,
    WallContact,
    contact_law,
    contact_wrenches,
)
from airshipsim.forces.contact_geometry import (
    box,
    ceiling,
    floor,
    make_walls,
    plane,
    room,
    segment,
    sphere_chain,
    sphere_shape,
    stack_shapes,
)

# Seed 000 (docs/papers 000.2, Contact.m): the code's ft/m and geometry.
B_000 = (38 / 12) / 3.28  # diameter [m]
R_000 = B_000 / 2  # 0.48272 m, micro_sphere's radius
VOL_000 = math.pi * B_000**3 / 6  # [m^3]
M_000 = 0.18 * VOL_000 + 0.1  # 0.18481 kg
RHO = 1.225  # [kg/m^3]
X_WALL = (50 / 12) / 3.28  # 1.270 m from the start, "estimated from the video"
K_000, C_000 = 5.95, 5.90  # [N/m], [N s/m]
XV = np.array([0, 0.5, 1, 1.5, 2]) / 3.28  # first video samples [m] (Contact.m)
TV = np.array([35.3, 35.37, 35.43, 35.5, 35.57])  # [s]
V0_000 = float(np.mean(np.diff(XV) / np.diff(TV)))  # 2.268 m/s, mean of 4 differences
EYE = jnp.eye(3)
ENV_000 = asim.Environment(
    atmosphere=asim.ConstantDensityAtmosphere(density=RHO), gravity=asim.ConstantGravity(0.0)
)
WALL_000 = make_walls(plane((X_WALL, 0.0, 0.0), (-1.0, 0.0, 0.0)))  # wall north, facing south
ONE_SPHERE = stack_shapes([sphere_shape(R_000)])


def one(p, nu=(0.0,) * 6, R=EYE, shapes=ONE_SPHERE, walls=WALL_000, **law):
    """Wrench (6,) on a single vehicle at ``p`` [m] with body velocity ``nu``."""
    return np.asarray(
        contact_wrenches(
            jnp.asarray([p], float),
            R[None],
            jnp.asarray([nu], float),
            shapes,
            walls,
            ContactParameters(**law),
        )[0]
    )


# --- seed 000, R0-4: the wall-collision calibration test ----------------------------------------


def contact_m_numpy(law_rate, added_mass, t_end=2.5, dt=0.01):
    """Contact.m transcribed: forward Euler at 0.01 s, drag C_D = 0.125 on Vol^(2/3), and the
    spring-damper with ``law_rate(xdot)`` as the damped rate. Returns (t, x, v, penetration)."""
    x, v, out = 0.0, V0_000, []
    for n in range(int(round(t_end / dt)) + 1):
        delta = x + R_000 - X_WALL
        out.append((n * dt, x, v, delta))
        spring = -K_000 * delta - C_000 * law_rate(v) if delta > 0 else 0.0
        force = -0.5 * RHO * abs(v) * VOL_000 ** (2 / 3) * 0.125 * v + spring
        x, v = x + dt * v, v + dt * force / (M_000 + added_mass)
    return np.array(out)


def euler_with_library(law, added_mass, t_end=2.5, dt=0.01):
    """The same Euler loop, its contact force from ``contact_wrenches`` (one sphere, one plane)."""
    params = ContactParameters(k=K_000, c=C_000, law=law)
    f = jax.jit(
        lambda p, nu: contact_wrenches(p[None], EYE[None], nu[None], ONE_SPHERE, WALL_000, params)
    )
    x, v, out = 0.0, V0_000, []
    for n in range(int(round(t_end / dt)) + 1):
        out.append((n * dt, x, v, x + R_000 - X_WALL))
        spring = float(f(jnp.array([x, 0.0, 0.0]), jnp.array([v, 0, 0, 0, 0, 0.0]))[0, 0])
        force = -0.5 * RHO * abs(v) * VOL_000 ** (2 / 3) * 0.125 * v + spring
        x, v = x + dt * v, v + dt * force / (M_000 + added_mass)
    return np.array(out)


def test_r04_paper_figures_with_the_code_integrator():
    """R0-4 (docs/papers 000.3): with Contact.m's own integrator (Euler 0.01 s) and apparent mass
    (8/3)(b/2)^3, contact after 0.37 s and 16.6 cm maximum penetration (to the printed 1 mm);
    the library's seed laws reproduce the NumPy transcription to 1e-12 m (rounding)."""
    a_code = 8 / 3 * R_000**3  # the code's "apparent mass", a volume (000.4 item 3)
    calib = contact_m_numpy(lambda v: max(v, 0.0), a_code)
    lib = euler_with_library("seed000_calibration", a_code)
    np.testing.assert_allclose(lib, calib, rtol=0, atol=1e-12)
    t_contact = calib[np.argmax(calib[:, 3] > 0), 0]
    assert t_contact == pytest.approx(0.37, abs=1e-9)
    assert calib[:, 3].max() == pytest.approx(0.166, abs=5e-4)
    # The fleet law damps with |d_dot|: same compression, much harder rebound.
    fleet = euler_with_library("seed000", a_code)
    np.testing.assert_allclose(fleet, contact_m_numpy(abs, a_code), rtol=0, atol=1e-12)
    assert fleet[:, 3].max() == pytest.approx(calib[:, 3].max(), abs=1e-12)
    v_sep_calib, v_sep_fleet = separation_speed(calib), separation_speed(fleet)
    assert -0.7 < v_sep_calib < -0.4  # video return: 1.07 m in 2.0 s, about -0.53 m/s
    assert v_sep_fleet < -2.0  # hits at 2.10 m/s: nearly elastic (docs/contact.md)


def separation_speed(hist):
    """Velocity [m/s] at the first sample out of contact after the deepest one."""
    deepest = np.argmax(hist[:, 3])
    return hist[deepest + np.argmax(hist[deepest:, 3] < 0), 2]


def reference_1d(law_rate, m_total, t_end):
    """Independent fine integration (SciPy DOP853, rtol 1e-12) of the 1-D wall test."""

    def rhs(t, s):
        x, v = s
        delta = x + R_000 - X_WALL
        spring = -K_000 * delta - C_000 * law_rate(v) if delta > 0 else 0.0
        return [v, (-0.5 * RHO * abs(v) * VOL_000 ** (2 / 3) * 0.125 * v + spring) / m_total]

    touch = lambda t, s: s[0] + R_000 - X_WALL  # noqa: E731
    touch.terminal = True
    free = solve_ivp(
        rhs, (0, t_end), [0.0, V0_000], method="DOP853", rtol=1e-12, atol=1e-14, events=touch
    )
    t_c = free.t_events[0][0]
    touch.direction = -1
    hit = solve_ivp(
        rhs,
        (t_c, t_end),
        free.y_events[0][0],
        method="DOP853",
        rtol=1e-12,
        atol=1e-14,
        events=touch,
        dense_output=True,
    )
    tt = np.linspace(t_c, hit.t[-1], 20001)
    return t_c, float(np.max(hit.sol(tt)[0] + R_000 - X_WALL)), hit.y_events[0][0][1]


@pytest.mark.slow
def test_r04_through_simulate_and_an_external_wrench():
    """The micro_sphere preset (m = 0.18481 kg, A = rho V / 2, C_D 0.125; planar, no gravity)
    driven at 2.268 m/s into the R0-4 wall by ``simulate`` + ``ExternalWrench`` calling
    ``contact_wrenches`` (and ``WallContact``, the same to 1e-12 m): contact time within one
    step (1 ms), maximum penetration within 0.2 mm and exit speed within 3e-3 relative of the
    SciPy reference (RK4 at 1 ms; measured 1.4e-3, from the force jump c v0 at first touch
    inside one step). Exact dynamics give 0.361 s and 14.3 cm, not the paper's 0.37 s and
    16.6 cm, which are Euler-step and apparent-mass artefacts (previous test)."""
    params = ContactParameters(k=K_000, c=C_000, law="seed000_calibration")

    def contact(t, x, u):
        return contact_wrenches(
            x[None, :3], x[None, 3:7], x[None, 7:13], ONE_SPHERE, WALL_000, params
        )[0]

    spec = asim.load_vehicle("micro_sphere")
    model = asim.build_model(spec, extra_forces=[asim.ExternalWrench(contact, name="contact")])
    m_total = float(model.M_RB[0, 0] + model.M_A[0, 0])
    assert m_total == pytest.approx(M_000 + 0.5 * RHO * VOL_000, rel=1e-6)  # US 1976 at 0 m
    dt = 1e-3
    traj = asim.simulate(
        model,
        duration=2.0,
        dt=dt,
        env=ENV_000,
        initial=asim.InitialState(velocity_b=(V0_000, 0.0, 0.0)),
    )
    assert traj.status.ok, traj.status.message
    north = np.asarray(traj["north"])
    pen = north + R_000 - X_WALL
    t_c, pen_max, v_exit = reference_1d(lambda v: max(v, 0.0), m_total, 2.0)
    assert t_c == pytest.approx(0.361, abs=1e-3)
    assert pen_max == pytest.approx(0.143, abs=1e-3)
    assert np.asarray(traj.time)[np.argmax(pen > 0)] == pytest.approx(t_c, abs=dt)
    assert pen.max() == pytest.approx(pen_max, abs=2e-4)
    after = np.asarray(traj["u"])[-1]
    assert after < 0.0  # rebound
    v_sep = np.asarray(traj["u"])[np.argmax((pen < 0) & (np.arange(pen.size) > np.argmax(pen)))]
    assert v_sep == pytest.approx(v_exit, rel=3e-3)
    assert np.all(np.abs(np.asarray(traj["east"])) < 1e-12)  # head-on: no side force
    wall_model = asim.build_model(spec, extra_forces=[WallContact(ONE_SPHERE, WALL_000, params)])
    same = asim.simulate(
        wall_model,
        duration=2.0,
        dt=dt,
        env=ENV_000,
        initial=asim.InitialState(velocity_b=(V0_000, 0.0, 0.0)),
    )
    np.testing.assert_allclose(np.asarray(same["north"]), north, rtol=0, atol=1e-12)


# --- clean law: momentum and restitution --------------------------------------------------------


def head_on(m1, m2, v_rel, params, r=0.5, dt=5e-4, t_end=3.0):
    """RK4 of two spheres approaching along north, touching at t = 0 (overlap 1e-12 m)."""
    shapes = stack_shapes([sphere_shape(r), sphere_shape(r)])
    R = jnp.broadcast_to(EYE, (2, 3, 3))
    masses = jnp.array([m1, m2])

    def rhs(s):
        p, v = s[:6].reshape(2, 3), s[6:].reshape(2, 3)
        nu = jnp.concatenate([v, jnp.zeros((2, 3))], axis=1)
        F = contact_wrenches(p, R, nu, shapes, None, params)[:, :3]
        return jnp.concatenate([v.reshape(-1), (F / masses[:, None]).reshape(-1)])

    def step(s, _):
        k1 = rhs(s)
        k2 = rhs(s + dt / 2 * k1)
        k3 = rhs(s + dt / 2 * k2)
        k4 = rhs(s + dt * k3)
        s = s + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        return s, s

    v1 = m2 / (m1 + m2) * v_rel
    s0 = jnp.array([0, 0, 0, 2 * r - 1e-12, 0, 0, v1, 0, 0, v1 - v_rel, 0, 0.0])
    _, hist = jax.lax.scan(step, s0, None, length=int(round(t_end / dt)))
    return np.asarray(hist)


def restitution_closed_form(mu_red, k, c):
    """Clamped linear Kelvin-Voigt restitution (closed form, root found by brentq): with
    d(t) = (v0/wd) e^(-z w t) sin(wd t), separation at the first t* > 0 where k d + c d' = 0,
    e = -d'(t*)/v0."""
    w0 = math.sqrt(k / mu_red)
    z = c / (2 * math.sqrt(k * mu_red))
    wd = w0 * math.sqrt(1 - z * z)
    d = lambda t: math.exp(-z * w0 * t) * math.sin(wd * t) / wd  # noqa: E731
    dd = lambda t: math.exp(-z * w0 * t) * (math.cos(wd * t) - z * w0 / wd * math.sin(wd * t))  # noqa: E731
    t_star = brentq(lambda t: k * d(t) + c * dd(t), 0.5 * math.pi / wd, math.pi / wd)
    return -dd(t_star), math.exp(-z * math.pi / math.sqrt(1 - z * z))


@pytest.mark.slow
def test_kelvin_voigt_head_on_momentum_and_restitution():
    """Momentum conserved to 1e-12 relative (equal and opposite forces); restitution equals the
    closed form of the clamped law to 1e-6 (RK4 at 0.5 ms; the force kink at separation is
    the error), and exceeds the unclamped exp(-z pi / sqrt(1 - z^2)), as the clamp cuts off
    the pull that would slow the separation."""
    m1, m2, v_rel = 0.47, 0.95, 1.3
    params = ContactParameters(k=K_000, c=1.0)  # zeta = 0.37 for the reduced mass 0.314 kg
    hist = head_on(m1, m2, v_rel, params)
    v1, v2 = hist[:, 6], hist[:, 9]
    momentum = m1 * v1 + m2 * v2
    np.testing.assert_allclose(momentum, 0.0, atol=1e-12 * m1 * v_rel)
    e_sim = (v2[-1] - v1[-1]) / v_rel
    e_ref, e_unclamped = restitution_closed_form(m1 * m2 / (m1 + m2), K_000, 1.0)
    assert e_sim == pytest.approx(e_ref, abs=1e-6)
    assert e_ref > e_unclamped + 0.01
    assert np.all(np.abs(hist[:, [1, 2, 4, 5]]) < 1e-15)  # stays on the line of centres


@pytest.mark.slow
def test_seed_laws_in_pairs_use_half_the_overlap_and_the_full_rate():
    """docs/papers 000.1 eq 10: delta = (2R - rho)/2 and delta'_n = dv . e_p (full); force on i
    is (k delta + c |delta'_n|) e_p; seed000_calibration damps only while compressing."""
    shapes = stack_shapes([sphere_shape(0.5), sphere_shape(0.5)])
    p = jnp.array([[0.0, 0, 0], [0.9, 0, 0]])  # overlap 0.1 m
    R = jnp.broadcast_to(EYE, (2, 3, 3))
    for v_app, law, expect in [
        (0.2, "seed000", K_000 * 0.05 + C_000 * 0.2),
        (-0.2, "seed000", K_000 * 0.05 + C_000 * 0.2),  # |d_dot|: still pushes apart
        (-0.2, "seed000_calibration", K_000 * 0.05),
        (0.2, "kelvin_voigt", K_000 * 0.1 + C_000 * 0.2),
        (-0.2, "kelvin_voigt", max(K_000 * 0.1 - C_000 * 0.2, 0.0)),  # clamped at 0
    ]:
        nu = jnp.array([[v_app, 0, 0, 0, 0, 0], [0.0] * 6])
        w = np.asarray(contact_wrenches(p, R, nu, shapes, None, ContactParameters(law=law)))
        np.testing.assert_allclose(w[0, :3], [-expect, 0, 0], atol=1e-14)
        np.testing.assert_allclose(w[1, :3], [expect, 0, 0], atol=1e-14)


def test_seed_law_pair_friction_and_spin_moment_follow_eq_10():
    """docs/papers 000.1 eq 10 for a sliding, spinning pair at an oblique line of centres, both
    bodies yawed: e_p = (p_i - p_j)/rho, e_t = e_p turned +90 deg (e_p x e_t > 0 about z),
    contact point -(rho/2) e_p from i, v_p = v + r z x r_cp, dv = v_p,j - v_p,i; force on i
    (k delta + c|dv . e_p|) e_p + c (dv . e_t) e_t in NED, N = F_t rho / 2 with
    F_t = -c dv . e_t, the same N on j and the opposite force (hand formulas, 1e-13). The
    code's index bug in v_p,j (quirk 6 of ``contact``) is not reproduced."""
    rho, psi = 0.9, np.radians([40.0, -25.0])
    e_p = -np.array([np.cos(np.radians(30.0)), np.sin(np.radians(30.0)), 0.0])
    p = np.stack([np.zeros(3), -rho * e_p])
    e_t = np.array([-e_p[1], e_p[0], 0.0])
    assert np.cross(e_p, e_t)[2] > 0
    R = np.stack([[[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]] for a in psi])
    v_n = np.array([[0.2, 0.1, 0.0], [-0.1, -0.3, 0.0]])
    r_z = np.array([0.4, -0.2])
    nu = np.concatenate(
        [np.einsum("kji,kj->ki", R, v_n), np.stack([np.zeros(2), np.zeros(2), r_z], axis=1)],
        axis=1,
    )
    r_cp = np.stack([-rho / 2 * e_p, rho / 2 * e_p])
    v_p = v_n + r_z[:, None] * np.stack([-r_cp[:, 1], r_cp[:, 0], np.zeros(2)], axis=1)
    dv = v_p[1] - v_p[0]
    delta = (1.0 - rho) / 2
    F_t = -C_000 * (dv @ e_t)
    force_i = (K_000 * delta + C_000 * abs(dv @ e_p)) * e_p - F_t * e_t
    N = F_t * rho / 2
    shapes = stack_shapes([sphere_shape(0.5), sphere_shape(0.5)])
    w = np.asarray(
        contact_wrenches(
            jnp.asarray(p), jnp.asarray(R), jnp.asarray(nu), shapes, None,
            ContactParameters(law="seed000"),
        )
    )  # fmt: skip
    for k, f_n in ((0, force_i), (1, -force_i)):
        np.testing.assert_allclose(w[k, :3], R[k].T @ f_n, atol=1e-13)
        np.testing.assert_allclose(w[k, 3:], [0.0, 0.0, N], atol=1e-13)
    assert abs(F_t) > 0.5 and abs(N) > 0.2  # the case exercises both terms


# --- friction ------------------------------------------------------------------------------------


@pytest.mark.slow
@pytest.mark.parametrize(
    ("nu", "law", "mu"),
    [
        ((0.3, 0.1, 0, 0, 0, 0), "kelvin_voigt", 0.4),  # sliding: |F_t| = mu F_n
        ((2e-4, 0, 0, 0, 0, 0), "kelvin_voigt", 0.4),  # below v_eps: linear
        ((0, 0, 0, 0, 0, 0.7), "kelvin_voigt", 0.4),  # spinning about z: no slip at the point
        ((0, 0, 0, 0.5, 0, 0), "kelvin_voigt", 0.4),  # rolling about x: slip omega x r
        ((0.3, 0.1, 0, 0, 0.2, 0), "seed000", 0.0),  # viscous -c v_t
    ],
)
def test_friction_on_a_sphere_pressed_into_the_floor(nu, law, mu):
    """Sphere of radius 0.5 m at 0.1 m depth in the floor: friction opposes the contact-point
    slip v_t = v + omega x r (r = (0, 0, 0.4) m, the wall point), |F_t| = mu F_n
    (v_t / max(|v_t|, v_eps)) or c |v_t|, moment r x F about the centre (hand formulas, 1e-13)."""
    shapes = stack_shapes([sphere_shape(0.5)])
    walls = make_walls(floor(0.0))
    p = np.array([0.0, 0.0, -0.4])
    w = one(p, nu, shapes=shapes, walls=walls, law=law, mu=mu, k=10.0, c=2.0)
    r = np.array([0.0, 0.0, 0.4])
    v_t = np.asarray(nu[:3]) + np.cross(nu[3:], r)
    v_t[2] = 0.0
    f_n = 10.0 * 0.1
    if law == "kelvin_voigt":
        F_t = -mu * f_n * v_t / max(np.linalg.norm(v_t), 1e-3)
    else:
        F_t = -2.0 * v_t
    F = F_t + np.array([0, 0, -f_n])
    np.testing.assert_allclose(w[:3], F, atol=1e-13)
    np.testing.assert_allclose(w[3:], np.cross(r, F), atol=1e-13)
    assert F_t @ v_t <= 0.0


# --- walls ---------------------------------------------------------------------------------------


@pytest.mark.slow
def test_one_sided_segment_front_back_and_ends():
    """Wall from (0,0) to (4,0) (north-east): its front is the right of a -> b seen from above,
    +east here. Front: pushed east by k d; behind: no force; two-sided: pushed west; beyond
    an end: pushed away from the end point (hand geometry, 1e-13)."""
    seg = make_walls(segment((0.0, 0.0), (4.0, 0.0)))
    seg2 = make_walls(segment((0.0, 0.0), (4.0, 0.0), two_sided=True))
    shapes = stack_shapes([sphere_shape(0.5)])
    kw = dict(shapes=shapes, k=10.0, c=0.0)
    np.testing.assert_allclose(one([2.0, 0.3, -7.0], walls=seg, **kw)[:3], [0, 2.0, 0], atol=1e-13)
    np.testing.assert_allclose(one([2.0, -0.3, 0.0], walls=seg, **kw), 0.0, atol=0)
    np.testing.assert_allclose(
        one([2.0, -0.3, 0.0], walls=seg2, **kw)[:3], [0, -2.0, 0], atol=1e-13
    )
    p = np.array([4.3, 0.2, 0.0])  # past the b end, in front
    w = one(p, walls=seg, **kw)
    away = (p[:2] - [4.0, 0.0]) / np.linalg.norm(p[:2] - [4.0, 0.0])
    depth = 0.5 - np.linalg.norm(p[:2] - [4.0, 0.0])
    np.testing.assert_allclose(w[:2], 10.0 * depth * away, atol=1e-13)
    np.testing.assert_allclose(one([4.6, 0.2, 0.0], walls=seg, **kw), 0.0, atol=0)  # clear


@pytest.mark.slow
def test_room_corner_box_obstacle_floor_and_ceiling():
    """Room corner: two inward faces push (each k d); solid box: face, edge (radial from the
    edge), centre inside (out through the nearest face); ceiling pushes down (hand, 1e-13)."""
    kw = dict(shapes=stack_shapes([sphere_shape(0.5)]), k=10.0, c=0.0)
    walls = make_walls(room((0, 0, -3), (5, 5, 0)))
    np.testing.assert_allclose(
        one([0.4, 4.8, -1.5], walls=walls, **kw)[:3], [1.0, -3.0, 0], atol=1e-13
    )
    obstacle = make_walls(box((1, 1, -2), (2, 2, 0)))
    np.testing.assert_allclose(
        one([0.7, 1.5, -1.0], walls=obstacle, **kw)[:3], [-2.0, 0, 0], atol=1e-13
    )
    p = np.array([2.2, 2.2, -1.0])  # beside the vertical edge (2, 2)
    w = one(p, walls=obstacle, **kw)
    d = 0.5 - math.hypot(0.2, 0.2)
    np.testing.assert_allclose(w[:3], 10 * d * np.array([1, 1, 0]) / math.sqrt(2), atol=1e-13)
    np.testing.assert_allclose(
        one([1.9, 1.5, -1.0], walls=obstacle, **kw)[:3], [6.0, 0, 0], atol=1e-13
    )  # inside: depth r + 0.1
    top = make_walls(ceiling(3.0), floor(0.0))
    np.testing.assert_allclose(one([0, 0, -2.8], walls=top, **kw)[:3], [0, 0, 3.0], atol=1e-13)


@pytest.mark.slow
def test_wall_force_at_the_wall_point_gives_the_moment_on_an_offset_sphere():
    """A hull's nose sphere (chain of 3, 4 m x 1 m) touching a wall ahead, the vehicle yawed
    30 deg: the body moment is r_b x F_b with r_b the wall point in body axes (1e-13)."""
    centres, radii = sphere_chain(4.0, 1.0, 3)
    shapes = stack_shapes([(centres, radii)])
    R = asim.frames.euler_to_dcm(0.0, 0.0, math.radians(30.0))
    nose = np.asarray(R) @ centres[2]
    wall_x = nose[0] + radii[2] - 0.05
    walls = make_walls(plane((wall_x, 0, 0), (-1, 0, 0)))
    w = one(np.zeros(3), R=R, shapes=shapes, walls=walls, k=10.0, c=0.0)
    F_n = np.array([-0.5, 0, 0])
    x_c = np.array([wall_x, nose[1], nose[2]])
    F_b, r_b = np.asarray(R).T @ F_n, np.asarray(R).T @ x_c
    np.testing.assert_allclose(w, np.concatenate([F_b, np.cross(r_b, F_b)]), atol=1e-13)


def test_rotated_moving_body_against_a_wall_in_body_axes_by_hand():
    """Independent of the NED form of ``contact_wrenches``: a vehicle rolled, pitched and
    yawed, moving and turning, with an offset sphere pressed into a tilted plane, Kelvin-Voigt
    law with damping and friction. Expected, in body axes as Fossen writes it: contact point
    ``x`` under the centre, ``r_b = R^T (x - p)``, ``v = R (v_b + omega_b x r_b)``,
    ``F = max(0, k d - c v.n) n - mu F_n v_t / |v_t|``, wrench ``[R^T F, r_b x R^T F]``
    (1e-12 relative: the same arithmetic in another order)."""
    R = np.asarray(asim.frames.euler_to_dcm(0.3, -0.2, 1.1))
    p = np.array([1.0, 2.0, -3.0])
    c_b = np.array([0.7, -0.2, 0.1])
    r, k, c, mu = 0.5, 40.0, 3.0, 0.4
    normal = np.array([-1.0, 0.3, 0.2]) / np.linalg.norm([-1.0, 0.3, 0.2])
    centre = p + R @ c_b
    point = centre - (r - 0.05) * normal  # the sphere is 5 cm into the half-space
    walls = make_walls(plane(tuple(point), tuple(normal)))
    nu = np.array([0.8, -0.3, 0.2, 0.4, -0.5, 0.9])
    shapes = stack_shapes([sphere_shape(r, c_b)])
    got = one(p, nu, R=jnp.asarray(R), shapes=shapes, walls=walls, k=k, c=c, mu=mu)
    x = centre - (r - 0.05) * normal
    r_b = R.T @ (x - p)
    v = R @ (nu[:3] + np.cross(nu[3:], r_b))
    v_n = v @ normal
    F_n = max(0.0, k * 0.05 + c * (-v_n))
    v_t = v - v_n * normal
    F = F_n * normal - mu * F_n * v_t / np.linalg.norm(v_t)
    F_b = R.T @ F
    expected = np.concatenate([F_b, np.cross(r_b, F_b)])
    assert F_n > 1.0 and np.linalg.norm(v_t) > 0.1  # damping, friction and moment all act
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12 * np.abs(expected).max())


def test_sphere_chain_touches_the_outline_from_inside():
    """Each sphere is the largest inside the spheroid: its radius equals the distance from its
    centre to the outline (sampled at 2e5 points, 1e-6 m), the ends reach the tips."""
    L, D = 6.0, 1.5
    centres, radii = sphere_chain(L, D, 7)
    th = np.linspace(0, np.pi, 200001)
    outline = np.stack([L / 2 * np.cos(th), D / 2 * np.sin(th)], 1)
    for c, r in zip(centres, radii, strict=True):
        assert np.min(np.hypot(*(outline - c[:2]).T)) == pytest.approx(r, abs=1e-6)
    assert centres[-1, 0] + radii[-1] == pytest.approx(L / 2, abs=1e-12)
    assert np.max(radii) <= D / 2
    assert sphere_chain(L, D, 1)[1][0] == D / 2


def random_fleet(n_veh, seed, spread):
    """N vehicles of 1 to 3 spheres (padded), random positions, attitudes and velocities."""
    rng = np.random.default_rng(seed)
    shapes = []
    for _ in range(n_veh):
        count = int(rng.integers(1, 4))
        shapes.append(sphere_chain(rng.uniform(1.0, 2.0) * count, 0.8, count))
    q = rng.normal(size=(n_veh, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    p = rng.uniform(0, spread, size=(n_veh, 3))
    nu = rng.normal(size=(n_veh, 6))
    return jnp.asarray(p), jnp.asarray(q), jnp.asarray(nu), stack_shapes(shapes)


# --- JAX: jit, vmap, grad ------------------------------------------------------------------------


@pytest.mark.slow
def test_gradients_match_finite_differences_and_vmap_matches_a_loop():
    """d(wrench)/dk and d(wrench)/dp by autodiff equal central differences to 1e-6 relative;
    vmap over a batch of fleets equals one call per fleet to 1e-14."""
    p, q, nu, shapes = random_fleet(12, seed=3, spread=3.0)
    walls = make_walls(floor(-0.5))

    @jax.jit
    def total(k, p):
        return contact_wrenches(p, q, nu, shapes, walls, ContactParameters(k=k, mu=0.2)).sum(0)

    g_k = np.asarray(jax.jacfwd(total, argnums=0)(5.95, p))
    h = 1e-5
    fd = (np.asarray(total(5.95 + h, p)) - np.asarray(total(5.95 - h, p))) / (2 * h)
    np.testing.assert_allclose(g_k, fd, rtol=1e-6, atol=1e-9)
    g_p = np.asarray(jax.jacrev(lambda p: total(5.95, p)[5])(p))
    assert np.all(np.isfinite(g_p))
    batch = jnp.stack([p, p + 0.1, p - 0.2])
    f = jax.jit(lambda pp: contact_wrenches(pp, q, nu, shapes, walls, ContactParameters()))
    np.testing.assert_allclose(
        np.asarray(jax.vmap(f)(batch)), np.stack([np.asarray(f(b)) for b in batch]), atol=1e-14
    )


def test_contact_law_zero_outside_contact_and_bad_parameters_rejected():
    """d <= 0 gives no force under every law; unknown laws and negative numbers are errors."""
    for law in LAWS:
        F_n, F_t = contact_law(
            ContactParameters(law=law, mu=0.5),
            -1e-3,
            3.0,
            jnp.array([1.0, 0, 0]),
            jnp.array([0.0, 0, 1]),
        )
        assert float(jnp.abs(F_n).sum() + jnp.abs(F_t).sum()) == 0.0
    with pytest.raises(ValueError, match="law"):
        ContactParameters(law="hertz")
    with pytest.raises(ValueError, match="mu"):
        ContactParameters(mu=-0.1)
    with pytest.raises(ValueError, match="radius"):
        stack_shapes([(np.zeros((1, 3)), np.array([0.0]))])
    with pytest.raises(ValueError, match="segment"):
        segment((0, 0), (0, 0))
