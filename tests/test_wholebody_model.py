"""The 55-DOF whole-body model built from de Leva (1996) (predyn.model.anthropometry).

Tolerances:
- masses: the model's total is mass_kg to 1e-9 kg by construction (the pelvis takes the
  rounding residual of the other links, which the data file stores to 1e-6 kg);
- positions: the data file stores lengths to 1e-6 m, so geometric identities (symmetry,
  flat feet, scaling) hold to a few 1e-6 m;
- stature: the vertex sits at the stature for the straight-leg home posture (the stature
  closure of anthropometry.py makes it exact up to storage rounding); the neutral posture
  flexes the knee 7 deg (the book's lower knee limit) with 3.5 deg at hip and ankle, which
  lowers the pelvis by (L_thigh + L_shank)(1 - cos 3.5 deg) = 1.6 mm: the neutral check
  allows 3 mm (0.2 % of stature). Separately, the uncorrected stack of de Leva's
  straight-line segment lengths must be within 3 % of the reference stature (it is 1.7 %
  long for the male table, 0.5 % short for the female one): the published table is
  consistent to that level, which is what justifies a single uniform closure factor;
- Table 7.1: the book's model is its own (GEBOD, an individual of unstated stature, 75.8 kg);
  segment-parameter sets for the same population differ by up to ~30 % per segment mass
  (Dempster/Winter thigh 10.0 % of body mass vs de Leva 14.16 %) and ~10 % in limb length
  (joint-centre definitions), while group masses (trunk, head, arm, leg) agree to ~5 %.
  The data file sets 15 % for unambiguous limb lengths, 30 % for single segment masses and
  10 % for group masses and the total.
"""

import math

import numpy as np
import pytest
import yaml

from predyn.dynamics import Dynamics
from predyn.errors import InputError
from predyn.model import load_model, model_from_dict
from predyn.model.anthropometry import (
    forward_kinematics,
    format_table71,
    load_segment_table,
    mirror_map,
    point_positions,
    segment_mass_fractions,
    table71_rows,
    whole_body_model,
)
from predyn.schemas import read_yaml

MODEL_FILE = __import__("pathlib").Path(__file__).resolve().parents[1] / "config" / "models" / "wholebody.yaml"
M = np.diag([1.0, 1.0, -1.0])
DEG = math.pi / 180


@pytest.fixture(scope="module")
def model_dict():
    return whole_body_model()


@pytest.fixture(scope="module")
def skel(model_dict):
    return model_from_dict(model_dict)


@pytest.fixture(scope="module")
def dyn(skel):
    return Dynamics(skel)


def q_of(skel, base="neutral", **deg):
    q = skel.neutral.copy() if base == "neutral" else np.zeros(skel.ndof)
    for name, v in deg.items():
        j = skel.joints[skel.joint_index(name)]
        q[j.index] = v * DEG if j.revolute else v
    return q


def subtree(skel, name):
    root = skel.joint_index(name)
    out, stack = [], [root]
    while stack:
        i = stack.pop()
        out.append(i)
        stack += skel.children(i)
    return out


# -- structure ---------------------------------------------------------------------------------
def test_dofs_and_branches(skel):
    names = skel.dof_names
    assert skel.ndof == 55 and len(set(names)) == 55
    assert names[:6] == ["pelvis_tx", "pelvis_ty", "pelvis_tz", "pelvis_tilt", "pelvis_list", "pelvis_rotation"]
    assert [skel.joints[i].type for i in range(6)] == ["prismatic"] * 3 + ["revolute"] * 3
    assert all(j.link.mass == 0 for j in skel.joints[:5])  # virtual links
    assert all(j.revolute for j in skel.joints[6:])
    pelvis = skel.joint_index("pelvis_rotation")
    spine_end = skel.joint_index("spine4_rotation")
    # branches from the pelvis: right leg, left leg, spine; from the spine end: arms and head
    assert sorted(skel.joints[c].name for c in skel.children(pelvis)) == [
        "hip_flexion_l",
        "hip_flexion_r",
        "spine1_flexion",
    ]
    assert sorted(skel.joints[c].name for c in skel.children(spine_end)) == [
        "clavicle_elevation_l",
        "clavicle_elevation_r",
        "neck_lower_flexion",
    ]
    for side in "rl":
        assert len(subtree(skel, f"hip_flexion_{side}")) == 7
        assert len(subtree(skel, f"clavicle_elevation_{side}")) == 9
    assert len(subtree(skel, "neck_lower_flexion")) == 5
    spine = subtree(skel, "spine1_flexion")
    assert len(spine) == 12 + 2 * 9 + 5  # spine + what hangs from it
    assert sum(1 for n in names if n.startswith("spine")) == 12
    # the book's z-order: global, right leg, left leg, spine, right arm, left arm, head
    assert names[6:13] == [
        f"{d}_r"
        for d in (
            "hip_flexion",
            "hip_adduction",
            "hip_rotation",
            "knee_flexion",
            "ankle_dorsiflexion",
            "ankle_inversion",
            "toe_flexion",
        )
    ]
    assert names[32:41] == [
        f"{d}_r"
        for d in (
            "clavicle_elevation",
            "clavicle_protraction",
            "shoulder_flexion",
            "shoulder_abduction",
            "shoulder_rotation",
            "elbow_flexion",
            "forearm_pronation",
            "wrist_flexion",
            "wrist_deviation",
        )
    ]
    assert names[50:] == [
        "neck_lower_flexion",
        "neck_lower_bending",
        "neck_lower_rotation",
        "neck_upper_flexion",
        "neck_upper_bending",
    ]


def test_stacked_joints_are_zero_length_dh_rows(model_dict):
    for j in model_dict["joints"]:
        assert j["dh"]["a"] == 0.0 and j["dh"]["d"] == 0.0
        assert j["dh"]["alpha"] % 90 == 0 and j["dh"]["theta"] % 90 == 0
        if "origin" in j and "rpy" in j["origin"]:
            assert all(a % 90 == 0 for a in j["origin"]["rpy"])


def test_model_from_dict_and_data_file(model_dict):
    skel = model_from_dict(model_dict)
    assert skel.name == "wholebody"
    data = read_yaml(MODEL_FILE)
    assert data == model_dict, "config/models/wholebody.yaml is stale: run tools/make_wholebody_model.py"
    assert load_model(MODEL_FILE).digest == skel.digest


def test_anatomical_maps_and_limits(skel):
    anat = {j.name: j.anatomical for j in skel.joints}
    assert all(anat[n] is not None for n in skel.dof_names[3:])
    assert all(anat[n] is None for n in skel.dof_names[:3])

    def lim(name):
        j = skel.joints[skel.joint_index(name)]
        return np.round(np.array([j.lower, j.upper]) / DEG, 9).tolist()

    # book Table 5.1 / 7.3, signs mapped to q > 0 = flexion / adduction / internal / dorsiflexion
    for side in "rl":
        assert lim(f"knee_flexion_{side}") == [7, 138]
        assert lim(f"hip_flexion_{side}") == [-41, 102]
        assert lim(f"hip_adduction_{side}") == [-46, 34]
        assert lim(f"hip_rotation_{side}") == [-49, 32]
        assert lim(f"ankle_dorsiflexion_{side}") == [-54.5, 20]
        assert lim(f"shoulder_flexion_{side}") == [-19, 111]
        assert lim(f"shoulder_abduction_{side}") == [-23, 123.5]
    for k in (1, 2, 3, 4):
        assert lim(f"spine{k}_flexion") == [-9.5, 21]
        assert lim(f"spine{k}_bending") == [-11, 11]
        assert lim(f"spine{k}_rotation") == [-13.5, 13.5]
    assert all(skel.lower <= skel.neutral) and all(skel.neutral <= skel.upper)
    assert skel.neutral[skel.joint_index("knee_flexion_r")] == pytest.approx(7 * DEG)


# -- mass properties ---------------------------------------------------------------------------
@pytest.mark.parametrize("stature, mass, sex", [(1.75, 78.0, "male"), (1.62, 61.3, "female"), (1.9, 101.7, "male")])
def test_total_mass(stature, mass, sex):
    skel = model_from_dict(whole_body_model(stature, mass, sex))
    assert abs(skel.total_mass - mass) < 1e-9


@pytest.mark.parametrize("sex", ["male", "female"])
def test_segment_mass_fractions_match_de_leva(sex):
    mass = 70.0
    skel = model_from_dict(whole_body_model(1.7, mass, sex))
    tab = load_segment_table(sex=sex)
    published_total = sum(
        tab[s]["mass_pct"] * n
        for s, n in [
            ("head_cerv", 1),
            ("upper_trunk_cerv", 1),
            ("middle_trunk", 1),
            ("lower_trunk", 1),
            ("upper_arm", 2),
            ("forearm", 2),
            ("hand", 2),
            ("thigh", 2),
            ("shank_ajc", 2),
            ("foot", 2),
        ]
    )
    assert published_total == pytest.approx(100.0 if sex == "male" else 99.99, abs=1e-9)
    m = {j.name: j.link.mass / mass for j in skel.joints}
    pct = {s: tab[s]["mass_pct"] / published_total for s in tab if not s.startswith("_")}
    expect = {
        ("pelvis_rotation",): pct["lower_trunk"],
        ("spine1_rotation", "spine2_rotation"): pct["middle_trunk"],
        ("spine3_rotation", "spine4_rotation"): pct["upper_trunk_cerv"],
        ("neck_lower_rotation", "neck_upper_bending"): pct["head_cerv"],
    }
    for s in "rl":
        expect |= {
            (f"hip_rotation_{s}",): pct["thigh"],
            (f"knee_flexion_{s}",): pct["shank_ajc"],
            (f"ankle_inversion_{s}", f"toe_flexion_{s}"): pct["foot"],
            (f"clavicle_protraction_{s}",): 0.0,
            (f"shoulder_rotation_{s}",): pct["upper_arm"],
            (f"forearm_pronation_{s}",): pct["forearm"],
            (f"wrist_deviation_{s}",): pct["hand"],
        }
    # masses are stored to 1e-6 kg and the pelvis takes the residual of ~30 roundings: 3e-7 of 70 kg
    for links, frac in expect.items():
        assert sum(m[n] for n in links) == pytest.approx(frac, abs=3e-7), links
    assert segment_mass_fractions(tab)["thigh"] == pytest.approx(pct["thigh"])


def test_inertia_tensors_positive_definite(skel):
    for j in skel.joints:
        if j.link.mass == 0:
            assert np.allclose(j.link.inertia_com, 0)
            continue
        ev = np.linalg.eigvalsh(np.asarray(j.link.inertia_com))
        assert ev.min() > 0, j.name
        # a real body: principal moments satisfy the triangle inequality
        assert ev[0] + ev[1] >= ev[2] * (1 - 1e-9), j.name
        assert np.linalg.eigvalsh(j.link.pseudo_inertia).min() > 0, j.name


# -- geometry at the home / neutral posture -----------------------------------------------------
def test_standing_height(skel, dyn, model_dict):
    stature = model_dict["metadata"]["stature_m"]
    head = [p for p in skel.points if p.frame == skel.joint_index("neck_upper_bending")]
    # straight-leg home q = 0 (pelvis at the origin): vertex above the soles = stature
    pos0, _, _ = dyn.points(np.zeros(skel.ndof), np.zeros(skel.ndof), np.zeros(skel.ndof))
    pos0 = np.asarray(pos0)
    y0 = {p.name: pos0[1, k] for k, p in enumerate(skel.points)}
    sole = min(y0[p.name] for p in skel.points if p.kind == "contact")
    assert max(y0[p.name] for p in head) - sole == pytest.approx(stature, abs=5e-6)
    # neutral posture (knee 7 deg): the highest head point within 3 mm below the stature
    pos, _, _ = dyn.points(skel.neutral, 0 * skel.neutral, 0 * skel.neutral)
    top = max(np.asarray(pos)[1, k] for k, p in enumerate(skel.points) if p in head)
    assert stature - 3e-3 <= top <= stature + 1e-6
    # the uncorrected de Leva stack is within 3 % of the reference stature
    assert abs(model_dict["metadata"]["stature_closure"] - 1) < 0.03
    assert abs(whole_body_model(1.6, 55, "female")["metadata"]["stature_closure"] - 1) < 0.03


def test_feet_on_the_ground_at_neutral(skel, dyn):
    q = skel.neutral
    assert q[skel.joint_index("pelvis_ty")] == pytest.approx(0.91, abs=0.03)  # hip height ~0.52 stature
    pos, _, _ = dyn.points(q, 0 * q, 0 * q)
    pos = np.asarray(pos)
    for k, p in enumerate(skel.points):
        if p.kind == "contact":
            assert abs(pos[1, k]) < 1e-5, p.name
        else:
            assert pos[1, k] > 0.005, p.name
    # whole-body COM above the support polygon (heels to toe tips, between the feet's edges)
    c, _, _ = dyn.com(q, 0 * q, 0 * q)
    c = np.asarray(c).ravel()
    P = {p.name: pos[:, k] for k, p in enumerate(skel.points)}
    assert P["heel_r"][0] < c[0] < P["toe_r"][0]
    assert P["ball_lat_l"][2] < c[2] < P["ball_lat_r"][2]
    assert 0.53 < c[1] / 1.75 < 0.58  # COM height ~55 % of stature


def test_left_right_symmetry_at_home(skel):
    for q in (np.zeros(skel.ndof), skel.neutral):
        P = point_positions(skel, q)
        for name, p in P.items():
            if name.endswith("_r"):
                assert np.allclose(P[name[:-2] + "_l"], M @ p, atol=1e-9), name
            elif not name.endswith("_l"):
                assert abs(p[2]) < 1e-9, name
        A = forward_kinematics(skel, q)
        for j in skel.joints:
            if j.name.endswith("_r"):
                o_l = A[skel.joint_index(j.name[:-2] + "_l"), :3, 3]
                assert np.allclose(o_l, M @ A[j.index, :3, 3], atol=1e-9)
                c_r = A[j.index] @ np.array([*j.link.com, 1.0])
                jl = skel.joints[skel.joint_index(j.name[:-2] + "_l")]
                c_l = A[jl.index] @ np.array([*jl.link.com, 1.0])
                assert np.allclose(c_l[:3], M @ c_r[:3], atol=1e-9)
                assert jl.link.mass == j.link.mass
                assert np.allclose(jl.link.inertia_com, j.link.inertia_com)  # same local numbers by construction


def mirror_q(skel, q):
    index, sign = mirror_map(skel)
    return sign * q[index]


def test_mirror_posture_mirrors_every_point(skel):
    rng = np.random.default_rng(7)
    for _ in range(5):
        q = rng.uniform(skel.lower, skel.upper)
        q[:3] = rng.uniform(-1, 1, 3)
        P, Pm = point_positions(skel, q), point_positions(skel, mirror_q(skel, q))
        for name, p in P.items():
            twin = name[:-1] + ("l" if name.endswith("_r") else "r") if name[-2:] in ("_r", "_l") else name
            assert np.allclose(Pm[twin], M @ p, atol=1e-9), name


@pytest.mark.parametrize(
    "dof, deg, point, axis, sign",
    [
        ("hip_flexion_r", 30, "knee_r", 0, +1),  # knee forward
        ("hip_adduction_r", 20, "knee_r", 2, -1),  # right knee medial (-z)
        ("hip_adduction_l", 20, "knee_l", 2, +1),  # left knee medial (+z)
        ("hip_rotation_r", 20, "toe_r", 2, -1),  # internal rotation: toes in
        ("knee_flexion_r", 40, "ankle_r", 0, -1),  # ankle backward
        ("ankle_dorsiflexion_r", 15, "toe_r", 1, +1),  # toes up
        ("ankle_inversion_r", 15, "ball_med_r", 1, +1),  # medial edge up
        ("ankle_inversion_l", 15, "ball_med_l", 1, +1),
        ("toe_flexion_r", 20, "toe_r", 1, -1),  # toe tip down
        ("spine1_flexion", 15, "head_top", 0, +1),  # trunk forward
        ("spine2_bending", 10, "head_top", 2, +1),  # bends to the right
        ("spine3_rotation", 10, "eye", 2, +1),  # turns to the right
        ("neck_lower_flexion", 20, "eye", 1, -1),  # head nods forward, eyes down
        ("neck_lower_bending", 20, "head_top", 2, +1),
        ("neck_lower_rotation", 20, "eye", 2, +1),
        ("neck_upper_bending", 10, "head_top", 2, +1),
        ("clavicle_elevation_r", 20, "shoulder_r", 1, +1),
        ("clavicle_elevation_l", 20, "shoulder_l", 1, +1),
        ("clavicle_protraction_r", 15, "shoulder_r", 0, +1),
        ("clavicle_protraction_l", 15, "shoulder_l", 0, +1),
        ("shoulder_flexion_r", 40, "elbow_r", 0, +1),
        ("shoulder_abduction_r", 40, "elbow_r", 2, +1),  # lateral
        ("shoulder_abduction_l", 40, "elbow_l", 2, -1),
        ("elbow_flexion_r", 60, "wrist_r", 0, +1),
        ("forearm_pronation_r", 40, "wrist_radial_r", 2, -1),  # thumb side turns medially
        ("forearm_pronation_l", 40, "wrist_radial_l", 2, +1),
        ("wrist_flexion_r", 40, "fingertip_r", 2, -1),  # palm faces the thigh: flexion medially
        ("wrist_deviation_r", 15, "fingertip_r", 0, +1),  # radial: towards the thumb (forward)
        ("pelvis_tilt", 10, "head_top", 0, -1),  # q > 0 = posterior tilt (anatomical sign -1)
        ("pelvis_list", 10, "asis_r", 1, -1),  # q > 0 = right side down (sign -1)
        ("pelvis_rotation", 10, "asis_r", 0, +1),  # q > 0 = right side forward (sign +1)
    ],
)
def test_anatomical_directions(skel, dof, deg, point, axis, sign):
    P0 = point_positions(skel, q_of(skel))
    P1 = point_positions(skel, q_of(skel, **{dof: deg}))
    assert sign * (P1[point][axis] - P0[point][axis]) > 1e-3


def test_shoulder_internal_rotation_with_elbow_flexed(skel):
    base = {"elbow_flexion_r": 90, "elbow_flexion_l": 90}
    P0 = point_positions(skel, q_of(skel, **base))
    P1 = point_positions(skel, q_of(skel, **base, shoulder_rotation_r=30, shoulder_rotation_l=30))
    assert P1["hand_r"][2] < P0["hand_r"][2] - 1e-2 and P1["hand_l"][2] > P0["hand_l"][2] + 1e-2


def test_scaling_with_stature_and_mass():
    a = whole_body_model(1.75, 78.0)
    b = whole_body_model(1.60, 78.0)
    c = whole_body_model(1.75, 60.0)
    r = 1.60 / 1.75
    for ja, jb, jc in zip(a["joints"], b["joints"], c["joints"]):
        if "origin" in ja:
            assert np.allclose(np.array(jb["origin"]["xyz"]), r * np.array(ja["origin"]["xyz"]), atol=2e-6)
        la, lb, lc = (j.get("link", {"mass": 0.0}) for j in (ja, jb, jc))
        assert lb["mass"] == pytest.approx(la["mass"], abs=1e-6)
        assert lc["mass"] == pytest.approx(la["mass"] * 60 / 78, abs=1e-6)
        if la["mass"] > 0:
            assert np.allclose(np.array(lb["com"]), r * np.array(la["com"]), atol=2e-6)
            assert np.allclose(np.array(lb["inertia"]), r * r * np.array(la["inertia"]), rtol=1e-5, atol=1e-9)
            assert np.allclose(np.array(lc["inertia"]), 60 / 78 * np.array(la["inertia"]), rtol=1e-5, atol=1e-9)
    for pa, pb in zip(a["points"], b["points"]):
        assert np.allclose(np.array(pb["position"]), r * np.array(pa["position"]), atol=2e-6)
    ty = lambda m: next(j["neutral"] for j in m["joints"] if j["name"] == "pelvis_ty")  # noqa: E731
    assert ty(b) == pytest.approx(r * ty(a), abs=2e-6)


def test_bad_arguments():
    with pytest.raises(InputError, match="sex"):
        whole_body_model(sex="other")
    with pytest.raises(InputError, match="stature_m"):
        whole_body_model(stature_m=-1.0)
    with pytest.raises(InputError, match="mass_kg"):
        whole_body_model(mass_kg=float("nan"))


# -- dynamics and the book's Table 7.1 ----------------------------------------------------------
def test_static_standing_global_forces(skel, dyn):
    """Quiet standing with no ground forces: the vertical global generalized force carries the
    body weight, the other global forces vanish (the mid-line of the model is its symmetry plane)."""
    q = skel.neutral
    tau = dyn.tau(q, 0 * q, 0 * q)
    g = 9.8062
    assert tau[skel.joint_index("pelvis_ty")] == pytest.approx(78.0 * g, rel=1e-12)
    for n in ("pelvis_tx", "pelvis_tz", "pelvis_list", "pelvis_rotation"):
        assert abs(tau[skel.joint_index(n)]) < 1e-9, n
    # symmetric posture: right and left torques equal
    for j in skel.joints:
        if j.name.endswith("_r"):
            assert tau[j.index] == pytest.approx(tau[skel.joint_index(j.name[:-2] + "_l")], abs=1e-9)


def test_against_book_table_7_1(model_dict, capsys):
    rows = table71_rows(model_dict)
    with capsys.disabled():
        print("\n55-DOF model (1.75 m, 78 kg male, de Leva 1996) vs. the book's Table 7.1")
        print(format_table71(rows))
    tested = [r for r in rows if r["tested"]]
    assert len(tested) >= 15
    bad = [(r["link"], r["quantity"], r["ratio"]) for r in tested if abs(r["ratio"] - 1) > r["tolerance"]]
    assert not bad, bad


def test_mass_matrix_positive_definite(skel, dyn):
    """Every DOF carries inertia (no massless chain ends) at the neutral posture."""
    q, z = skel.neutral, np.zeros(skel.ndof)
    bias = dyn.tau(q, z, z)
    mm = np.column_stack([dyn.tau(q, z, np.eye(skel.ndof)[i]) - bias for i in range(skel.ndof)])
    assert np.allclose(mm, mm.T, atol=1e-9)
    ev = np.linalg.eigvalsh(0.5 * (mm + mm.T))
    assert ev.min() > 1e-6
    assert mm[1, 1] == pytest.approx(78.0, rel=1e-12)  # vertical translation: the whole mass


def test_dof_groups_are_declared_once_in_the_model():
    """Issue 9 sec. 5: legs, arms, spine, determinants as named DOF groups of the model file
    (generated from wholebody55.yaml), partitioning the body; unknown names are an error."""
    skel = load_model(MODEL_FILE)
    g = skel.dof_groups
    assert {"virtual", "legs", "arms", "spine", "neck", "determinants", "determinants_lifting"} <= set(g)
    body = [*g["virtual"], *g["legs"], *g["arms"], *g["spine"], *g["neck"]]
    assert sorted(body) == sorted(skel.dof_names) and len(body) == skel.ndof == 55
    assert list(g["legs"]) == [*g["leg_r"], *g["leg_l"]] and list(g["arms"]) == [*g["arm_r"], *g["arm_l"]]
    # the lifting determinants: walking's but the hips' adduction, and the trunk and arms
    assert set(g["determinants"]) - {"hip_adduction_r", "hip_adduction_l"} <= set(g["determinants_lifting"])
    assert skel.dof_group("determinants")[:2] == ["hip_flexion_r", "hip_flexion_l"]
    with pytest.raises(KeyError, match="no DOF group"):
        skel.dof_group("tail")
    data = yaml.safe_load(MODEL_FILE.read_text())
    data["dof_groups"]["legs"] = [*data["dof_groups"]["legs"], "tail_wag"]
    with pytest.raises(InputError, match="dof_groups.legs"):
        model_from_dict(data, file="bad.yaml")
