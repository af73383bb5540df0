"""Rendering of the scene decks: parameters, effects, errors, decks/ in sync (no LIGGGHTS run, but for the
model's set-up warning on a rendered deck, one step)."""

from __future__ import annotations

import json
import math
import re
import subprocess
import sys
from pathlib import Path

import pytest

from spdem.scenes import SceneError, render, render_text
from spdem.scenes.material import (
    choose_timestep,
    damping_ratio,
    damping_stability,
    dt_crit_coeff,
    dt_limit,
    gamman_for_restitution,
    material,
    temperature_factor,
)
from spdem.scenes.render_defaults import DECKS, ORDER, render_all
from spdem.scenes.template_library import library_template

ROOT = Path(__file__).resolve().parents[2]
PY = sys.executable


def commands(text: str) -> list[str]:
    """Deck lines that are commands (comments and blank lines dropped)."""
    return [ln.strip() for ln in text.splitlines() if ln.strip() and not ln.strip().startswith("#")]


def has(text: str, pattern: str) -> bool:
    return any(re.search(pattern, c) for c in commands(text))


@pytest.fixture(scope="module")
def bed_dir(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("bedgen")
    render("bed_generation", {}, d)
    return d


# ------------------------------------------------------------------ temperature, scales, dt
def test_table2_exact_and_fit():
    assert temperature_factor(30)[0] == 1.0
    assert temperature_factor(35)[0] == 0.12
    assert temperature_factor(37)[0] == 0.05
    assert temperature_factor(39)[0] == 0.015
    f36, src = temperature_factor(36)
    assert f36 == pytest.approx(math.exp(-0.52 * 5.0)) and "fit" in src
    assert temperature_factor(30.5)[0] == 1.0  # below the softening start: capped
    with pytest.raises(SceneError, match="temperature"):
        temperature_factor(40)
    with pytest.raises(SceneError, match="temperature"):
        temperature_factor(25)
    assert temperature_factor(41, allow_extrapolation=True)[0] == pytest.approx(math.exp(-0.52 * 10))


def test_scaling_rule_keeps_stiffness_and_strength():
    paper = material("paper")
    red = material("reduced")  # 5 sub-particles per agglomerate radius
    assert paper.r_sub == pytest.approx(5.5e-4) and paper.kn == pytest.approx(8.0e4)
    assert paper.rnb == pytest.approx(1.6) and paper.mu == pytest.approx(0.04)
    s = red.r_sub / paper.r_sub
    assert s == pytest.approx(2.0)
    assert red.kn / red.r_sub == pytest.approx(paper.kn / paper.r_sub)  # K_N ~ r_i
    assert red.rnb / red.r_sub**2 == pytest.approx(paper.rnb / paper.r_sub**2)  # R ~ r_i^2
    assert red.mu == paper.mu and red.kt == pytest.approx(2 / 7 * red.kn)
    with pytest.raises(SceneError, match="sub_per_radius"):
        material("paper", 5)


def test_damping_gives_the_restitution():
    mat = material("reduced")
    g = gamman_for_restitution(0.5, mat.kn, mat.mass)
    meff = mat.mass / 2
    zeta = g * meff / (2 * math.sqrt(mat.kn * meff))
    e = math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2))
    assert e == pytest.approx(0.5, rel=1e-9)


def test_timestep_rule_and_limit_message():
    mat = material("paper")
    dt = choose_timestep(mat, 1.0)
    assert dt == pytest.approx(0.1 * math.sqrt(mat.mass / mat.kn))
    assert choose_timestep(mat, 0.12) == pytest.approx(dt / math.sqrt(0.12))
    table = (ROOT / "plugin/hooke_bond_keywords.h").read_text()
    assert dt_crit_coeff() == float(re.search(r"HOOKE_BOND_CONSTANT\(dt_crit_coeff,\s*([0-9.]+)\)", table).group(1))
    assert damping_stability() == float(
        re.search(r"HOOKE_BOND_CONSTANT\(damping_stability,\s*([0-9.]+)\)", table).group(1)
    )
    limit = dt_limit(mat, 1.0, damping_ratio(0.5))
    with pytest.raises(SceneError) as err:
        render_text("tensile", {"scale": "paper", "timestep": 2 * limit})
    assert "timestep" in str(err.value) and f"{limit:.4g}" in str(err.value)
    t, ctx = render_text("tensile", {"scale": "paper", "timestep": 0.9 * limit})
    assert ctx.dt == pytest.approx(0.9 * limit)


# ------------------------------------------------------------------ effects in the decks
def test_tensile_deck_has_only_its_effects():
    t, ctx = render_text("tensile", {})
    assert not has(t, r"\bgravity\b")
    assert not has(t, r"wall/gran") and not has(t, r"mesh/surface") and not has(t, r"servo")
    assert not has(t, r"^dump\s"), "no periodic dumps in the lean tensile deck"
    assert has(t, r"setforce 0\.0 0\.0 0\.0") and has(t, r"^fix\s+table all print")
    assert len([c for c in commands(t) if c.startswith("write_dump")]) == len(ctx.dumps) == 4
    assert not has(t, r"^restart\s")


def test_compression_deck_has_plates_and_no_gravity():
    t, _ = render_text("compression", {})
    assert not has(t, r"\bgravity\b") and not has(t, r"servo")
    assert has(t, r"mesh/surface/stress file plate.stl") and has(t, r"move/mesh mesh top linear 0 0 -")
    assert not has(t, r"^dump\s")


def test_bed_generation_deck(bed_dir):
    t = (bed_dir / "in.bed_generation").read_text()
    assert has(t, r"fix\s+grav all gravity 9.81")
    assert not has(t, r"servo") and not has(t, r"mesh/surface")
    assert has(t, r"^restart\s+\d+ restart.a restart.b") and has(t, r"write_restart\s+bed.restart")
    assert not has(t, r"^dump\s")
    # default placement: copies deposited by spdem.scenes.packing, one data file
    assert has(t, r"^read_data\s+bed_atoms.data") and not has(t, r"insert/pack")
    data = (bed_dir / "bed_atoms.data").read_text().splitlines()
    assert data[2] == f"{136 * 63} atoms"
    ins, _ = render_text("bed_generation", {"placement": "insert"})
    assert has(ins, r"particletemplate/multiplespheres .* bonded yes") and has(
        ins, r"insert/pack .*particles_in_region 136"
    )


def test_deposited_copies_do_not_overlap(bed_dir):
    import numpy as np

    rows = [ln.split() for ln in (bed_dir / "bed_atoms.data").read_text().splitlines()[11:] if ln.strip()]
    assert rows[0][0] == "1" and len(rows) == 136 * 63
    xyz = np.array([[float(v) for v in r[4:7]] for r in rows])
    r = 1.1e-3
    assert np.all(np.hypot(xyz[:, 0], xyz[:, 1]) + r <= 0.0255) and np.all(xyz[:, 2] >= r)
    agg = np.arange(len(xyz)) // 63
    for k in range(0, 136, 17):  # a sample of the copies against all others
        mine = xyz[agg == k]
        other = xyz[agg != k]
        d = np.linalg.norm(mine[:, None, :] - other[None, :, :], axis=2)
        assert d.min() >= 2 * r, f"copy {k} overlaps another"


def test_bed_compression_load_and_no_load(bed_dir, tmp_path):
    loaded, ctx = render_text("bed_compression", {"bed": str(bed_dir), "load": 1.4}, tmp_path / "a")
    unloaded, _ = render_text("bed_compression", {"bed": str(bed_dir), "load": 0}, tmp_path / "b")
    # the plate: a mesh moved by the load's dynamics (move/mesh linear/variable), loaded with W = P A
    assert has(loaded, r"mesh/surface/stress file plate\.stl") and has(loaded, r"move/mesh mesh plate linear/variable")
    assert has(loaded, r"variable\s+ferr equal f_plate\[3\]-%s$" % re.escape(f"{1.4e3 * ctx.a_cyl:.6g}"))
    assert not has(unloaded, r"plate\.stl|mesh/surface|move/mesh")
    for t in (loaded, unloaded):
        assert has(t, r"\bgravity\b") and has(t, r"temperatureFactor v_Tfactor")
        assert has(t, r"variable\s+Tfactor equal .*exp\(") and not has(t, r"^dump\s")
    # time step: ramp at f = 1, load at the softened set
    assert ctx.dt2 == pytest.approx(ctx.dt / math.sqrt(0.12))


def test_bed_compression_wall_friction(bed_dir, tmp_path):
    """Off by default: the walls' friction is mu x the temperature factor (the material's line
    unchanged); wall_friction=0 makes the wall entries of fix m5 zero, the sub-particles' own mu stays."""
    base, ctx = render_text("bed_compression", {"bed": str(bed_dir), "load": 1.4}, tmp_path / "a")
    free, _ = render_text("bed_compression", {"bed": str(bed_dir), "load": 1.4, "wall_friction": 0}, tmp_path / "b")
    m5 = lambda t: [ln.split()[7:] for ln in t.splitlines() if ln.startswith("fix m5 ")]
    mu = ctx.mat.mu
    for row in m5(base):
        assert float(row[0]) == pytest.approx(mu) and float(row[1]) == pytest.approx(mu * 0.12)
    for row in m5(free):
        assert float(row[0]) == pytest.approx(mu) and [float(v) for v in row[1:]] == [0.0, 0.0, 0.0]
    assert len(m5(free)) == len(m5(base)) >= 1


def test_bed_compression_takes_a_named_set_over_the_beds(tmp_path):
    """The material comes from the bed unless a set is named: a set other than the bed's gives
    its own values (the creep law of reduced5_creep on a reduced5_ductile bed), the bed's own set
    or none keeps the bed's."""
    bed = tmp_path / "bed"
    render("bed_generation", {"set": "reduced5_ductile"}, bed)
    keys = ("creep_time", "creep_exponent", "creep_yield", "creep_stress_exponent")
    _, other = render_text("bed_compression", {"bed": str(bed), "set": "reduced5_creep"}, tmp_path / "a")
    assert [other.values[k] for k in keys] == [0.002, 0.82, 0.0, 2.0]
    for given in ({}, {"set": "reduced5_ductile"}):
        _, same = render_text("bed_compression", {"bed": str(bed), **given}, tmp_path / "b")
        assert [same.values[k] for k in keys] == [0.002, -0.5, 0.15, 1.0]
    # a value given by name still wins over the set's
    _, mixed = render_text(
        "bed_compression", {"bed": str(bed), "set": "reduced5_creep", "creep_yield": 0.1}, tmp_path / "c"
    )
    assert mixed.values["creep_yield"] == 0.1


def test_a_law_switched_on_a_beds_restart_only_by_appending(tmp_path):
    """The bed's restart holds its laws' contact history. LIGGGHTS (patch 0004) reads it into a
    layout that appends values (a law switched on from the load on, tests/test_bond_creep.py);
    a law switched off, or on before values the restart has, cannot be read: the render says
    which law and what to give instead."""
    creep_bed, plain_bed, adhesion_only = tmp_path / "creep_bed", tmp_path / "plain_bed", tmp_path / "adhesion_only"
    render("bed_generation", {"set": "reduced5_creep"}, creep_bed)
    render("bed_generation", {"set": "reduced5"}, plain_bed)
    render("bed_generation", {"set": "reduced5", "adhesion": True}, adhesion_only)
    # on a bed without the laws: creep and adhesion switched on (their values appended)
    _, on = render_text(
        "bed_compression", {"bed": str(plain_bed), "creep_time": 0.002, "adhesion": True}, tmp_path / "on"
    )
    assert on.values["creep_time"] == 0.002 and on.values["adhesion"]
    # creep's formed length comes before the contact age an adhesion bed holds: refused
    with pytest.raises(SceneError, match="can only gain values at the end") as err:
        render_text("bed_compression", {"bed": str(adhesion_only), "creep_time": 1e-3}, tmp_path / "e")
    assert err.value.param == "creep_time"
    with pytest.raises(SceneError, match="creep_time 1e6") as err:
        render_text("bed_compression", {"bed": str(creep_bed), "creep_time": 0.0}, tmp_path / "a")
    assert err.value.param == "creep_time"
    with pytest.raises(SceneError) as err:
        render_text("bed_compression", {"bed": str(creep_bed), "adhesion": False}, tmp_path / "b")
    assert err.value.param == "adhesion"
    # creep 'off' as the bed allows it: no flow within the run
    _, ctx = render_text("bed_compression", {"bed": str(creep_bed), "creep_time": 1e6}, tmp_path / "d")
    assert ctx.values["creep_time"] == 1e6


def test_bed_compression_ramps_from_the_beds_own_set(tmp_path):
    """A bed settled at a softened set: no ramp when the load's temperature is the bed's,
    else ln f goes linearly from the bed's factor to the target's."""
    bed35 = tmp_path / "bed35"
    render("bed_generation", {"temperature": 35}, bed35)
    same, ctx = render_text("bed_compression", {"bed": str(bed35), "temperature": 35}, tmp_path / "a")
    assert ctx.nramp == 0 and ctx.dt == pytest.approx(ctx.dt2)
    assert has(same, r"^variable\s+Tfactor equal 0\.12$")
    softer, ctx39 = render_text("bed_compression", {"bed": str(bed35), "temperature": 39}, tmp_path / "b")
    f39 = temperature_factor(39)[0]
    m = re.search(
        r"Tfactor equal \(step<v_nramp\)\*exp\(([-\d.e+]+)\+\(([-\d.e+]+)\)\*step/v_nramp\)",
        "\n".join(commands(softer)),
    )
    assert m and float(m.group(1)) == pytest.approx(math.log(0.12), rel=1e-5)
    assert float(m.group(1)) + float(m.group(2)) == pytest.approx(math.log(f39), rel=1e-5)
    # the ramp runs at the stiffer of the two sets (the bed's 0.12), the load at 39 C's
    assert ctx39.dt == pytest.approx(choose_timestep(ctx39.mat, 0.12, 0.1, None, zeta=ctx39.zeta))
    assert ctx39.dt2 > ctx39.dt


def test_scenes_read_eq5_literally_unless_told(tmp_path):
    on, _ = render_text("compression", {}, tmp_path / "a")
    off, _ = render_text("compression", {"shear_yield": False}, tmp_path / "b")
    assert has(on, r"^pair_style .*hooke/bond .*bondShearYield on") and "only tension breaks it" in on
    assert not has(off, r"bondShearYield") and has(off, r"^pair_style .*hooke/bond")


def test_packing_friction_only_while_packing(tmp_path):
    text, ctx = render_text("agglomerate", {"pack_friction": 1.0, "pack_rotation": True}, tmp_path / "a")
    cmds = commands(text)
    fr = [i for i, c in enumerate(cmds) if c.startswith("fix m5 ")]
    integr = [i for i, c in enumerate(cmds) if c.startswith("fix") and " integr " in f" {c} "]
    bond = [i for i, c in enumerate(cmds) if c.startswith("pair_style") and "bondFormUntil ${sform}" in c][0]
    pack = [i for i, c in enumerate(cmds) if c.startswith("fix") and "compact" in c.split()[:2]][0]
    assert len(fr) == 3 and cmds[fr[1]].endswith(" 1") and fr[1] < pack  # mu = 1 while packing
    assert fr[2] < bond and cmds[fr[2]].endswith(f" {ctx.mat.mu:g}")  # the material's mu from bonding on
    assert cmds[integr[0]].endswith("nve/sphere") and integr[0] < pack
    assert any("omegax 0.0" in c for c in cmds[pack:bond])
    plain, _ = render_text("agglomerate", {}, tmp_path / "b")
    assert sum(c.startswith("fix m5 ") for c in commands(plain)) == 1 and not has(plain, r"omegax")


def test_settling_friction_only_until_the_final_rest_check(tmp_path):
    for drag in (0.02, 0.0):
        text, ctx = render_text("bed_generation", {"settle_friction": 0.5, "drag_time": drag}, tmp_path / f"d{drag}")
        cmds = commands(text)
        fr = [i for i, c in enumerate(cmds) if c.startswith("fix m5 ")]
        final = [i for i, c in enumerate(cmds) if c.split()[:2] == ["label", "settle_loop"]][0]
        assert len(fr) == 3 and cmds[fr[1]].endswith(" 0.5") and fr[1] < final
        assert fr[2] < final and cmds[fr[2]].endswith(f" {ctx.mat.mu:g}")  # the material's mu at rest
        aid = [i for i, c in enumerate(cmds) if c.split()[:2] in (["label", "drag_loop"], ["label", "aided_loop"])]
        assert len(aid) == 1 and fr[1] < aid[0] < fr[2]
    plain, _ = render_text("bed_generation", {}, tmp_path / "plain")
    assert sum(c.startswith("fix m5 ") for c in commands(plain)) == 1 and "FRICTION_RESTORED" not in plain


def test_everything_on_adds_gravity_walls_dumps():
    t, _ = render_text("tensile", {"effects_all": True})
    assert has(t, r"\bgravity\b") and has(t, r"wall/gran .* xplane") and has(t, r"^dump\s+frames all custom 100 ")
    assert has(t, r"^thermo\s+100$")


def test_a_resumed_tensile_run_keeps_the_extra_effects():
    """Fixes are not kept in a restart file: a resumed run (it jumps past the insertion to
    label ends_fixed) defines gravity and the box walls again, or it would go on without them."""
    t, _ = render_text("tensile", {"effects_all": True, "restart_strain": 0.01})
    cmds = [" ".join(c.split()) for c in commands(t)]
    resumed = cmds[cmds.index("label ends_fixed") : cmds.index("label outputs")]
    assert any(c.startswith("fix grav all gravity") for c in resumed), resumed
    assert sum(" wall/gran " in c and "plane" in c for c in resumed) == 6, resumed
    lean, _ = render_text("tensile", {"restart_strain": 0.01})
    lean_cmds = [" ".join(c.split()) for c in commands(lean)]
    assert not any("gravity" in c or "plane" in c for c in lean_cmds[lean_cmds.index("label ends_fixed") :])


# ------------------------------------------------------------------ bad input
@pytest.mark.parametrize(
    "scene,values,param",
    [
        ("tensil", {}, "scene"),
        ("tensile", {"pull_sped": 1}, "pull_sped"),
        ("bed_compression", {"load": -1}, "load"),
        ("agglomerate", {"packing_fraction": 0.8}, "packing_fraction"),
        ("agglomerate", {"packing_fraction": 0}, "packing_fraction"),
        ("agglomerate", {"packing_fraction": -0.1}, "packing_fraction"),
        ("tensile", {"template": "/nonexistent/spheres.txt"}, "template"),
        ("compression", {"temperature": 45}, "temperature"),
        ("tensile", {"scale": "huge"}, "scale"),
        ("tensile", {"pull_speed": "fast"}, "pull_speed"),
        ("tensile", {"stop_fraction": 1.5}, "stop_fraction"),
        ("tensile", {"stop_fraction": 0.05, "restart_strain": 0.01}, "stop_fraction"),
        ("bed_generation", {"n_agg": 1000}, "n_agg"),
    ],
)
def test_bad_input_names_the_parameter(scene, values, param, bed_dir):
    if scene == "bed_compression":
        values = {**values, "bed": str(bed_dir)}
    with pytest.raises(SceneError) as err:
        render_text(scene, values)
    assert err.value.param == param and f"'{param}'" in str(err.value)


def test_cli_help_list_and_error_exit_code(tmp_path):
    r = subprocess.run([PY, "-m", "spdem.scenes", "--help"], capture_output=True, text=True)
    assert r.returncode == 0 and "render" in r.stdout and "sweep" in r.stdout and "list" in r.stdout
    r = subprocess.run([PY, "-m", "spdem.scenes", "list"], capture_output=True, text=True)
    assert r.returncode == 0 and all(s in r.stdout for s in ORDER)
    r = subprocess.run(
        [
            PY,
            "-m",
            "spdem.scenes",
            "render",
            "compression",
            "--out",
            str(tmp_path / "x"),
            "--set",
            "template=missing.txt",
        ],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2 and "parameter 'template'" in r.stderr and "missing.txt" in r.stderr
    r = subprocess.run(
        [
            PY,
            "-m",
            "spdem.scenes",
            "sweep",
            "bed_compression",
            "--out",
            str(tmp_path / "s"),
            "--vary",
            "load=0.5,-2",
            "--dry-run",
        ],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2 and "parameter 'load'" in r.stderr


# ------------------------------------------------------------------ run directory, manifest, decks/
def test_run_directory_holds_deck_inputs_manifest(tmp_path):
    deck = render("compression", {}, tmp_path / "c")
    d = deck.parent
    assert (d / "plate.stl").read_text().count("facet normal") == 2
    assert (d / "agglomerate.txt").is_file()
    man = json.loads((d / "manifest.json").read_text())
    assert man["scene"] == "compression" and man["parameters"]["scale"] == "reduced"
    assert man["liggghts"].startswith("LIGGGHTS") and "3.8" in man["liggghts"]
    assert re.match(r"^[0-9a-f]{40}", man["git_commit"]) or man["git_commit"] == "unknown"
    assert "gravity" in man["effects"]


def test_library_templates_exist_for_both_scales():
    for scale in ("reduced", "paper"):
        for shape, radius in (("sphere", 5.5e-3), ("sphere", 7.5e-3), ("cylinder", 5.5e-3)):
            assert library_template(scale, shape, radius).is_file(), library_template(scale, shape, radius)


def test_decks_folder_is_in_sync_with_templates(tmp_path):
    fresh = tmp_path / "decks"
    render_all(fresh)
    stale = []
    for f in sorted(fresh.rglob("*")):
        if f.is_file() and f.name != "manifest.json":
            ref = DECKS / f.relative_to(fresh)
            if not ref.is_file() or ref.read_bytes() != f.read_bytes():
                stale.append(str(f.relative_to(fresh)))
    assert not stale, f"decks/ is out of date (run 'make decks'): {stale}"


def test_each_shipped_deck_says_its_set_in_its_header():
    """Issue 25, item 3: the reduced decks are the README's model (reduced5) and say so; the
    paper-scale decks have no set, say in plain words that they are not calibrated, and give the
    command that renders the table's deck, set table1, the paper's model with nothing fitted (the
    bed's loading scenes: through bed_generation)."""
    for scale in ("reduced", "paper"):
        top = DECKS if scale == "reduced" else DECKS / "paper"
        for name in ORDER:
            text = (top / name / f"in.{name}").read_text()
            header = text[: text.index("# " + "=" * 76, 10)]
            man = json.loads((top / name / "manifest.json").read_text())
            if scale == "reduced":
                assert man["parameters"]["set"] == "reduced5", name
                assert "# Parameter set: reduced5 (sets/reduced5.toml)" in header, name
                assert "README.md's table and of make demo" in header, name
            else:
                assert man["parameters"]["set"] is None, name
                assert "# Parameter set: none: Table 1 as the paper states it" in header, name
                assert "not calibrated" in header and "differ from that table's" in header, name
                first = "bed_generation" if name.startswith("bed") or name == "cohesive_zone" else name
                assert f"python -m spdem.scenes render {first} --out DIR --set set=table1" in header, name


def test_outside_a_checkout_the_scenes_fail_clearly_or_use_spdem_root(tmp_path):
    """A non-editable install (the package copied away from the checkout) must not fall back
    to built-in constants: rendering fails naming the missing file and the two fixes; with
    SPDEM_ROOT it renders the same deck as the checkout."""
    import os
    import shutil

    shutil.copytree(
        ROOT / "postprocess" / "spdem", tmp_path / "site" / "spdem", ignore=shutil.ignore_patterns("__pycache__")
    )
    code = "import sys; from spdem.scenes import render_text; sys.stdout.write(render_text('tensile', {})[0])"
    env = {k: v for k, v in os.environ.items() if k not in ("SPDEM_ROOT", "SPDEM_TEMPLATES")}
    env["PYTHONPATH"] = str(tmp_path / "site")
    r = subprocess.run([PY, "-c", code], env=env, capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode != 0
    assert "hooke_bond_keywords.h" in r.stderr and "pip install -e postprocess" in r.stderr and "SPDEM_ROOT" in r.stderr
    r = subprocess.run(
        [PY, "-c", code], env={**env, "SPDEM_ROOT": str(ROOT)}, capture_output=True, text=True, cwd=tmp_path
    )
    assert r.returncode == 0, r.stderr
    assert r.stdout == render_text("tensile", {})[0]


def _matrix(text: str, name: str) -> list[float]:
    line = next(c for c in commands(text) if re.search(rf"property/global {name} peratomtypepair", c))
    return [float(x) for x in line.split("peratomtypepair", 1)[1].split()[1:]]


@pytest.mark.parametrize("temperature", [30.0, 35.0, 39.0])
def test_wall_pairs_do_not_stretch_the_bond_cutoff(temperature: float):
    """hooke/bond sizes its neighbour cut-off from the largest R_NB / K_N over every type pair.
    The wall type (2) is softened with the bed (K_N x f) but never bonds: its strengths must
    follow (x f), else the cut-off grows as 1/f (at 39 C: a neighbour list overflow on the demo's
    bed, 'boost neigh_modify one')."""
    t, _ = render_text("compression", {"temperature": temperature})
    kn, rnb, rtb = (_matrix(t, n) for n in ("kn", "bondNormalStrength", "bondTangentialStrength"))
    assert len(kn) == len(rnb) == len(rtb) == 4
    for k, s, st in zip(kn, rnb, rtb):
        assert s / k == pytest.approx(rnb[0] / kn[0], rel=1e-4)
        assert st / k == pytest.approx(rtb[0] / kn[0], rel=1e-4)


@pytest.mark.parametrize("scaled", [True, False])
def test_model_warns_when_a_type_pair_stretches_the_cutoff(liggghts, tmp_path, scaled: bool):
    """The deck's wall strengths unscaled (as before the fix above) at 39 C: hooke/bond warns at
    set-up, naming the type pair and the cut-off it would need; with the rendered deck it does not."""
    from spdem.running.decks import run_deck

    d = tmp_path / "c"
    render("compression", {"temperature": 39.0}, d)
    deck = d / "in.compression"
    lines = deck.read_text().splitlines()
    # the specimen is inserted in the first run; the model sizes its cut-off at the next set-up,
    # when the sub-particles' radius is known: keep the deck up to its second run, of one step
    runs = [k for k, ln in enumerate(lines) if ln.startswith("run ")]
    lines = lines[: runs[1]] + ["run             1"]
    if not scaled:
        rnb = _matrix(deck.read_text(), "bondNormalStrength")[0]
        lines = [
            re.sub(
                r"bondNormalStrength peratomtypepair 2 .*",
                f"bondNormalStrength peratomtypepair 2 {rnb:g} {rnb:g} {rnb:g} {rnb:g}",
                ln,
            )
            for ln in lines
        ]
    deck.write_text("\n".join(lines) + "\n")
    out = run_deck("in.compression", d / "run", source_dir=d)
    warned = re.search(r"WARNING: model hooke/bond: types (\d)-(\d): .*neighbour cut-off grows to ([0-9.]+)", out)
    if scaled:
        assert warned is None, warned
    else:
        assert warned and {warned.group(1), warned.group(2)} == {"1", "2"} and float(warned.group(3)) > 2.0


def test_a_rejected_render_leaves_nothing_behind(tmp_path):
    """A bad value is refused before a run directory is left: the folders the render would have
    made are gone again (before: an empty runs/x/y stayed), a folder that was there stays."""
    from spdem.commands.scenes import main

    assert main(["render", "tensile", "--out", str(tmp_path / "runs" / "bad"), "--set", "pull_speed=-1"]) == 2
    assert not (tmp_path / "runs").exists()
    (tmp_path / "kept").mkdir()
    with pytest.raises(SceneError, match="strain_max"):
        render("tensile", {"strain_max": "abc"}, tmp_path / "kept" / "a" / "b")
    assert (tmp_path / "kept").is_dir() and not any((tmp_path / "kept").iterdir())
    with pytest.raises(SceneError):
        render("tensile", {"pull_speed": -1}, tmp_path / "kept")
    assert (tmp_path / "kept").is_dir()
