"""Independent references of the vehicle checks: an articulated test system written both as a
railvib layout and with sympy.physics.mechanics (KanesMethod), and the hand-built linear
bounce/pitch model of a bogie coach.

The articulated system: a carrier body (bounce z_c, pitch θ_c), a body hinged to it at
y = a_h (relative pitch φ, centre of gravity b_h beyond the hinge) and a wheel mass (bounce z_w)
at y = y_w; a line spring-damper from the hinged body to the wheel mass, a vertical one from the
carrier to the ground and a longitudinal (y) one from the carrier to the ground; a constant load
on the hinged body; a wheel on the wheel mass and one on the hinged body. Frames follow railvib's
conventions (y forward, z down, positive pitch turns +y towards +z). Every value is a test value.
"""

from __future__ import annotations

import numpy as np

VALUES = {"m_c": 6000.0, "I_c": 3.0e4, "m_h": 2500.0, "I_h": 7.0e3, "m_w": 500.0,
          "a_h": 2.0, "b_h": 3.0, "y_w": 6.5, "k_1": 8.0e5, "c_1": 1.2e4, "k_2": 4.0e5,
          "c_2": 6.0e3, "k_3": 2.0e5, "c_3": 3.0e3, "load": 1.8e4, "R_1": 0.36, "R_2": 0.33}
"""Test values [kg, kg m², m, N/m, N s/m, N] of the articulated system (no source: made up to
exercise every kind of term)."""

_UNITS = {"m": "kg", "I": "kg m^2", "k": "N/m", "c": "N s/m", "l": "N"}


def articulated_layout_dict() -> dict:
    """The articulated system in railvib's layout format (the TOML tables as a dict)."""
    parameters = {name: {"value": value, "unit": _UNITS.get(name[0], "m"),
                         "description": name, "estimate": "validation test value"}
                  for name, value in VALUES.items()}

    def element(name, body_a, point_a, body_b, point_b, k, c, direction):
        return {"name": name, "body_a": body_a, "point_a": list(point_a), "body_b": body_b,
                "point_b": list(point_b), "stiffness": k, "damping": c,
                "direction": direction}

    return {
        "name": "validation_articulated",
        "description": "articulated system of the KanesMethod validation check",
        "parameters": parameters,
        "coordinates": [{"name": n} for n in ("z_c", "th_c", "phi", "z_w")],
        "bodies": [
            {"name": "carrier", "mass": "m_c", "pitch_inertia": "I_c",
             "chain": [["translate_z", "z_c"], ["rotate_x", "th_c"]]},
            {"name": "hinged", "parent": "carrier", "mass": "m_h", "pitch_inertia": "I_h",
             "chain": [["translate_y", "a_h"], ["rotate_x", "phi"], ["translate_y", "b_h"]]},
            {"name": "wheel", "mass": "m_w", "pitch_inertia": 0.0,
             "chain": [["translate_y", "y_w"], ["translate_z", "z_w"]]},
        ],
        "force_elements": [
            element("e1", "hinged", (1.0, 0.35), "wheel", (0.0, -0.05), "k_1", "c_1", "line"),
            element("e2", "carrier", (-2.5, 0.2), "ground", (-2.5, 1.2), "k_2", "c_2", "z"),
            element("e3", "carrier", (1.5, -0.3), "ground", (1.5, -0.3), "k_3", "c_3", "y"),
        ],
        "loads": [{"name": "p", "body": "hinged", "point": [0.5, 0.1], "force_z": "load"}],
        "wheels": [{"name": "w1", "body": "wheel", "point": [0, 0], "radius": "R_1"},
                   {"name": "w2", "body": "hinged", "point": [-1.0, 0.45], "radius": "R_2"}],
    }


def kanes_method_functions(gravity: float):
    """Mass matrix and forcing of the articulated system from sympy.physics.mechanics'
    KanesMethod, as numeric functions of (q0..q3, u0..u3, F1, F2) (wheel forces F, compression
    positive, acting upwards on the contact points)."""
    import sympy as sm
    import sympy.physics.mechanics as me

    t = me.dynamicsymbols._t
    q = me.dynamicsymbols("q0:4")
    u = me.dynamicsymbols("u0:4")
    F1, F2 = sm.symbols("F1 F2")
    v = {key: sm.Float(value) for key, value in VALUES.items()}
    z_c, th_c, phi, z_w = q
    N = me.ReferenceFrame("N")
    O = me.Point("O")
    O.set_vel(N, 0)
    C = N.orientnew("C", "Axis", (th_c, N.x))          # +y turns towards +z: x = y × z
    H = C.orientnew("H", "Axis", (phi, C.x))
    centre_c = O.locatenew("Gc", z_c * N.z)
    hinge = centre_c.locatenew("J", v["a_h"] * C.y)
    centre_h = hinge.locatenew("Gh", v["b_h"] * H.y)
    centre_w = O.locatenew("Gw", v["y_w"] * N.y + z_w * N.z)

    def moving(origin, name, vector):
        point = origin.locatenew(name, vector)
        point.set_vel(N, point.pos_from(O).dt(N))
        return point

    for point in (centre_c, centre_h, centre_w):
        point.set_vel(N, point.pos_from(O).dt(N))
    rest = dict.fromkeys(q, 0)
    forces = [(centre_c, v["m_c"] * gravity * N.z), (centre_h, v["m_h"] * gravity * N.z),
              (centre_w, v["m_w"] * gravity * N.z)]

    def spring_damper(a, b, k, c, direction):
        d = b.pos_from(a)
        measure = sm.sqrt(d.dot(d)) if direction is None else d.dot(direction)
        extension = measure - measure.subs(rest)
        tension = k * extension + c * extension.diff(t)
        unit = d / measure if direction is None else direction
        forces.extend([(a, tension * unit), (b, -tension * unit)])

    ground_2 = O.locatenew("G2", -2.5 * N.y + 1.2 * N.z)
    ground_2.set_vel(N, 0)
    ground_3 = O.locatenew("G3", 1.5 * N.y - 0.3 * N.z)
    ground_3.set_vel(N, 0)
    spring_damper(moving(centre_h, "A1", 1.0 * H.y + 0.35 * H.z),
                  moving(centre_w, "B1", -0.05 * N.z), v["k_1"], v["c_1"], None)
    spring_damper(moving(centre_c, "A2", -2.5 * C.y + 0.2 * C.z), ground_2, v["k_2"], v["c_2"],
                  N.z)
    spring_damper(moving(centre_c, "A3", 1.5 * C.y - 0.3 * C.z), ground_3, v["k_3"], v["c_3"],
                  N.y)
    forces.append((moving(centre_h, "P", 0.5 * H.y + 0.1 * H.z), v["load"] * N.z))
    forces.append((moving(centre_w, "K1", v["R_1"] * N.z), -F1 * N.z))   # contact: R below
    wheel_2 = moving(centre_h, "W2", -1.0 * H.y + 0.45 * H.z)
    forces.append((moving(wheel_2, "K2", v["R_2"] * N.z), -F2 * N.z))
    bodies = [me.RigidBody("carrier", centre_c, C, v["m_c"],
                           (me.inertia(C, v["I_c"], 0, 0), centre_c)),
              me.RigidBody("hinged", centre_h, H, v["m_h"],
                           (me.inertia(H, v["I_h"], 0, 0), centre_h)),
              me.Particle("wheel", centre_w, v["m_w"])]
    kane = me.KanesMethod(N, q_ind=q, u_ind=u,
                          kd_eqs=[qi.diff(t) - ui for qi, ui in zip(q, u, strict=True)])
    kane.kanes_equations(bodies, forces)
    qs, us = sm.symbols("qs0:4"), sm.symbols("us0:4")
    plain = dict(zip(q, qs, strict=True)) | dict(zip(u, us, strict=True))
    arguments = (*qs, *us, F1, F2)
    mass = sm.lambdify(arguments, me.msubs(kane.mass_matrix, plain), "numpy", cse=True)
    forcing = sm.lambdify(arguments, me.msubs(kane.forcing, plain), "numpy", cse=True)
    return mass, forcing


def coach_linear_model(p: dict) -> tuple[np.ndarray, np.ndarray]:
    """Mass and stiffness matrices (6, 6) of the half coach on a rigid rail (wheelsets held),
    built by hand from the parameters `p` of the coach preset: coordinates (z_car, θ_car, z_b1,
    θ_b1, z_b2, θ_b2); a secondary spring k_s from the car at y = ±l_c to each bogie, a primary
    spring k_p from each bogie at ±l_t to its held wheelset. V = Σ k (Δz)²/2 with the point of a
    body at y displaced by z + y θ."""
    m_c, I_c = p["car_body_mass"] / 2, p["car_body_pitch_inertia"] / 2
    m_b, I_b = p["bogie_mass"] / 2, p["bogie_pitch_inertia"] / 2
    k_s, k_p = p["secondary_stiffness"], p["primary_stiffness"]
    l_c, l_t = p["bogie_semi_distance"], p["wheelset_semi_distance"]
    M = np.diag([m_c, I_c, m_b, I_b, m_b, I_b])
    K = np.zeros((6, 6))
    for i_bogie, y_bogie in ((2, l_c), (4, -l_c)):
        g = np.zeros(6)
        g[[0, 1, i_bogie]] = (-1.0, -y_bogie, 1.0)     # z_bogie - (z_car + y θ_car)
        K += k_s * np.outer(g, g)
        for y_wheel in (l_t, -l_t):
            g = np.zeros(6)
            g[[i_bogie, i_bogie + 1]] = (1.0, y_wheel)  # (z_b + y θ_b) - z_wheel, z_wheel = 0
            K += k_p * np.outer(g, g)
    return M, K


def two_dof_frequencies(m1, m2, k11, k12, k22) -> np.ndarray:
    """Closed-form natural frequencies [Hz] of diag(m1, m2) with [[k11, k12], [k12, k22]]."""
    a, d = k11 / m1, k22 / m2
    root = np.sqrt((a - d) ** 2 + 4 * k12**2 / (m1 * m2))
    return np.sqrt([(a + d - root) / 2, (a + d + root) / 2]) / (2 * np.pi)
