#!/usr/bin/env python3
"""Write the hostile-input regression corpus (issue 14) into tests/data/hostile/.

Every case the hostile-input review found is kept here as an input file (or a command line) and
the error it must give: `cases.toml` lists them, and `headless/tests/hostile.rs` replays each
through the built `voltwake` with a time limit and a memory limit, asserting the exit code, the
message and that nothing panicked or aborted.

Small files are written into the folder and committed. Files that would be large (a zip bomb
that expands to 1.5 GiB) are written only with `--large DIR`, which the replay test calls into a
temporary folder. Deterministic: running the script again gives the same bytes.

    python3 scripts/hostile_inputs.py            # regenerate tests/data/hostile/
    python3 scripts/hostile_inputs.py --large D  # the large cases, into D
"""

import argparse
import io
import struct
import sys
import zipfile
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
OUT = REPO / "tests" / "data" / "hostile"
# From tests/data/hostile/ the repository root is three folders up.
UP = "../../../"


# --- .npy / .npz (an airwake table) --------------------------------------------------------

def npy(descr, shape, data=b""):
    """An .npy member: version 1.0 header (padded to 64 bytes) and raw data, written by hand so
    the header can lie about the shape or the dtype."""
    if isinstance(shape, int):
        shape = (shape,)
    shape_txt = "()" if shape == () else "(" + ", ".join(str(s) for s in shape) + ("," if len(shape) == 1 else "") + ")"
    header = "{'descr': '%s', 'fortran_order': False, 'shape': %s, }" % (descr, shape_txt)
    total = 10 + len(header) + 1
    header += " " * ((64 - total % 64) % 64) + "\n"
    return b"\x93NUMPY\x01\x00" + struct.pack("<H", len(header)) + header.encode("latin1") + data


def f8(*v):
    return struct.pack("<%dd" % len(v), *v)


def i8(*v):
    return struct.pack("<%dq" % len(v), *v)


def table_members(dims=(2, 2, 2)):
    """The members of a minimal valid airwake table (format version 1, still air on a 2×2×2
    lattice of 400 m × 400 m × 200 m around the 40 m × 40 m × 30 m building of the rooftop
    scene, reference wind 10 kt from the north as the shipped table)."""
    nx, ny, nz = dims
    n = nx * ny * nz * 3
    field = struct.pack("<%de" % n, *([0.0] * n))
    return {
        "format_version.npy": npy("<i8", (), i8(1)),
        "origin_m.npy": npy("<f8", (3,), f8(-200.0, -200.0, 0.0)),
        "spacing_m.npy": npy("<f8", (3,), f8(400.0, 400.0, 200.0)),
        "dims.npy": npy("<i8", (3,), i8(nx, ny, nz)),
        "building_extent_m.npy": npy("<f8", (3,), f8(40.0, 40.0, 30.0)),
        "building_pose.npy": npy("<f8", (4,), f8(0.0, 0.0, 0.0, 0.0)),
        "ref_wind_speed_mps.npy": npy("<f8", (), f8(5.144)),
        "ref_wind_from_rel_deg.npy": npy("<f8", (), f8(0.0)),
        "ref_wind_height_m.npy": npy("<f8", (), f8(10.0)),
        "mean_uvw.npy": npy("<f2", (nz, ny, nx, 3), field),
        "rms_uvw.npy": npy("<f2", (nz, ny, nx, 3), field),
    }


def write_zip(path, members, compress=zipfile.ZIP_STORED):
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", compress) as z:
        for name in sorted(members):
            info = zipfile.ZipInfo(name, date_time=(2026, 12, 25, 0, 0, 0))
            info.compress_type = compress
            z.writestr(info, members[name])
    path.write_bytes(buf.getvalue())
    return buf.getvalue()


def zip_size_lie(path):
    """A table whose `mean_uvw.npy` entry claims 4 GiB − 1 uncompressed in both the local header
    and the central directory (the reader once pre-allocated what the header said)."""
    data = bytearray(write_zip(path, table_members()))
    name = b"mean_uvw.npy"
    # local file header: signature PK\x03\x04, uncompressed size at offset 22
    for sig, off_size, off_name_len, off_name in ((b"PK\x03\x04", 22, 26, 30), (b"PK\x01\x02", 24, 28, 46)):
        pos = 0
        while True:
            pos = data.find(sig, pos)
            if pos < 0:
                break
            n = struct.unpack_from("<H", data, pos + off_name_len)[0]
            if bytes(data[pos + off_name:pos + off_name + n]) == name:
                struct.pack_into("<I", data, pos + off_size, 0xFFFFFFFF)
            pos += 4
    path.write_bytes(bytes(data))


def zip_bomb(path, gib=1.5):
    """A deflated member of `gib` GiB of zeros (≈ 1.5 MB on disk)."""
    import zlib

    members = table_members()
    comp = zlib.compressobj(9, zlib.DEFLATED, -15)
    chunk = bytes(1 << 24)
    raw = io.BytesIO()
    total = int(gib * (1 << 30))
    header = npy("<f2", (total // 2,))
    raw.write(comp.compress(header))
    left = total
    while left > 0:
        k = min(left, len(chunk))
        raw.write(comp.compress(chunk[:k]))
        left -= k
    raw.write(comp.flush())
    # Python's zipfile cannot take a pre-compressed stream: write it with a small member and
    # swap the bytes by hand is fragile; instead write the zip with zipfile streaming.
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        for name in sorted(members):
            if name == "mean_uvw.npy":
                continue
            z.writestr(name, members[name])
        with z.open(zipfile.ZipInfo("mean_uvw.npy", date_time=(2026, 12, 25, 0, 0, 0)), "w", force_zip64=True) as w:
            w.write(header)
            left = total
            while left > 0:
                k = min(left, len(chunk))
                w.write(chunk[:k])
                left -= k


# --- scenes and assets ---------------------------------------------------------------------

def rebase(text):
    """A shipped scene or asset's relative paths, for a copy in tests/data/hostile/."""
    return text.replace('"../assets/', '"' + UP + "assets/").replace('"../components/', '"' + UP + "assets/components/")


def shipped(rel):
    return (REPO / rel).read_text()


def replace_once(text, old, new):
    assert old in text, old
    return text.replace(old, new, 1)


def fixed_wing_asset(name, airframe_edit=None, top_edit=None):
    """A copy of the Velis asset (and its airframe when edited) under `name`."""
    top = shipped("assets/aircraft/velis_electro.toml")
    top = top.replace('"velis_electro/powertrain.toml"', '"' + UP + 'assets/aircraft/velis_electro/powertrain.toml"')
    if airframe_edit:
        af = shipped("assets/aircraft/velis_electro/airframe.toml")
        for old, new in airframe_edit:
            af = replace_once(af, old, new)
        (OUT / (name + ".airframe.toml")).write_text(af)
        top = top.replace('"velis_electro/airframe.toml"', '"' + name + '.airframe.toml"')
    else:
        top = top.replace('"velis_electro/airframe.toml"', '"' + UP + 'assets/aircraft/velis_electro/airframe.toml"')
    for old, new in top_edit or []:
        top = replace_once(top, old, new)
    (OUT / (name + ".aircraft.toml")).write_text(top)
    return name + ".aircraft.toml"


def kvny_scene(name, asset=None, edits=()):
    s = rebase(shipped("scenes/kvny_ktoa.toml"))
    if asset:
        s = replace_once(s, '"' + UP + 'assets/aircraft/velis_electro.toml"', '"' + asset + '"')
    for old, new in edits:
        s = replace_once(s, old, new)
    (OUT / (name + ".toml")).write_text(s)
    return name + ".toml"


def rooftop_scene(name, table, out=None, absolute=False):
    s = rebase(shipped("scenes/rooftop_approach_rotor1_fault.toml"))
    s = replace_once(
        s,
        'airwake = { table = "' + UP + 'assets/airwake/vertiport_10kt_n.npz", nested = ["' + UP
        + 'assets/airwake/vertiport_10kt_n.roof.npz", "' + UP + 'assets/airwake/vertiport_10kt_n.approach.npz"] }',
        'airwake = { table = "' + table + '" }',
    )
    if absolute:
        s = s.replace('"' + UP, '"' + str(REPO) + "/")
    ((out or OUT) / (name + ".toml")).write_text(s)
    return name + ".toml"


CASES = []


def case(name, what, args, exit, expect, env=None, large=False):
    CASES.append(dict(name=name, what=what, args=args, exit=exit, expect=expect, env=env or {}, large=large))


def build():
    OUT.mkdir(parents=True, exist_ok=True)
    for p in OUT.iterdir():
        if p.name != "README.md":
            p.unlink()

    # The controls: the same templates unchanged give no error, so each case below fails for
    # its own reason and not for the template's.
    write_zip(OUT / "npz_valid_small.npz", table_members())
    case("control_small_table", "the minimal table every npz case is cut from loads",
         ["validate", rooftop_scene("control_small_table", "npz_valid_small.npz")], 0, ["ok"])
    case("control_fixed_wing_copy", "the Velis asset copied here validates",
         ["validate", kvny_scene("control_fixed_wing_copy", fixed_wing_asset("velis_copy"))], 0, ["ok"])

    # Panics (exit 101) in the review.
    m = table_members()
    m["dims.npy"] = npy("<i8", (3,), i8(2, 2, 2 ** 62))
    write_zip(OUT / "npz_dims_wrap.npz", m)
    case("npz_dims_wrap", "dims = [2, 2, 2^62]: the element count wrapped to 0 (index out of bounds)",
         ["validate", rooftop_scene("npz_dims_wrap", "npz_dims_wrap.npz")], 1, ["npz_dims_wrap.npz", "dims"])
    m = table_members()
    m["kind.npy"] = npy("<U4611686018427387904", (), b"")
    write_zip(OUT / "npz_unicode_huge.npz", m)
    case("npz_unicode_huge", "dtype <U4611686018427387904 in an unused member (chunk size must be non-zero)",
         ["validate", rooftop_scene("npz_unicode_huge", "npz_unicode_huge.npz")], 1, ["npz_unicode_huge.npz", "kind"])
    m = table_members()
    m["provenance.npy"] = npy("<U0", (2 ** 60,), b"")
    write_zip(OUT / "npz_unicode_zero.npz", m)
    case("npz_unicode_zero", "dtype <U0 with shape (2^60,) (capacity overflow)",
         ["validate", rooftop_scene("npz_unicode_zero", "npz_unicode_zero.npz")], 1, ["npz_unicode_zero.npz", "provenance"])

    # Allocation aborts.
    zip_size_lie(OUT / "npz_zip_size_lie.npz")
    case("npz_zip_size_lie", "a zip entry claiming 4 GiB (the reader pre-allocated the claimed size)",
         ["validate", rooftop_scene("npz_zip_size_lie", "npz_zip_size_lie.npz")], 1, ["npz_zip_size_lie.npz"])
    m = table_members()
    m["provenance.npy"] = npy("<U1", (10 ** 12,), b"abcd")
    write_zip(OUT / "npz_strings_1e12.npz", m)
    case("npz_strings_1e12", "a string array of 10^12 elements (24 TB asked for)",
         ["validate", rooftop_scene("npz_strings_1e12", "npz_strings_1e12.npz")], 1, ["npz_strings_1e12.npz", "provenance"])
    case("npz_zip_bomb", "a deflated member expanding to 1.5 GiB (the review's bomb: 26 MB → 10.5 GB)",
         ["validate", "{large}/npz_zip_bomb.toml"], 1, ["npz_zip_bomb.npz", "the limit is 1073741824 bytes"], large=True)
    case("sweep_billion_points", "--vary …:1000000000 allocated 8 GB before the run-count check",
         ["sweep", UP + "scenes/kvny_ktoa.toml", "--vary", "atmosphere.isa_delta_c=-10:10:1000000000", "--out", "{tmp}/sweep"],
         1, ["1000000000"])
    header = ",".join("x%d" % i for i in range(16)) + ",y\n"
    (OUT / "fit_16_columns.csv").write_text(header + ",".join(["1"] * 17) + "\n")
    case("fit_16_inputs_degree_6", "16 inputs at degree 6 asked for a 44.8 GB matrix",
         ["fit", "fit_16_columns.csv", "--inputs", ",".join("x%d" % i for i in range(16)), "--output", "y",
          "--degree", "6", "--out", "{tmp}/model.json"], 1, ["74613 terms", "--max-gflop"])
    case("fit_10_inputs_degree_5", "10 inputs at degree 5 ran past 600 s",
         ["fit", "fit_16_columns.csv", "--inputs", ",".join("x%d" % i for i in range(10)), "--output", "y",
          "--degree", "5", "--out", "{tmp}/model.json"], 1, ["3003 terms", "GFLOP"])

    # Hangs.
    a = fixed_wing_asset("asset_dt_zero", top_edit=[("dt_s = 0.05", "dt_s = 0.0")])
    case("asset_dt_zero", "dt_s = 0 in an aircraft asset looped forever and validate passed it",
         ["validate", kvny_scene("asset_dt_zero", a)], 1, ["asset_dt_zero.aircraft.toml", "field `dt_s`"])
    a = fixed_wing_asset("asset_cl_alpha_2e32", airframe_edit=[("cl_alpha = 5.32", "cl_alpha = 4294967296.0")])
    case("asset_cl_alpha_2e32", "cl_alpha = 2^32 hung trim (a line search without an iteration limit)",
         ["validate", kvny_scene("asset_cl_alpha_2e32", a)], 1, ["cl_alpha"])
    a = fixed_wing_asset("asset_cd_de_huge", airframe_edit=[("cd_de = 0.06", "cd_de = 1.8e308")])
    case("asset_cd_de_huge", "cd_de = 1.8e308 hung trim",
         ["validate", kvny_scene("asset_cd_de_huge", a)], 1, ["cd_de"])
    eng = replace_once(shipped("assets/components/engine_si41_gasoline.toml"), "stroke_mm = 77.0", "stroke_mm = 1e308")
    (OUT / "engine_stroke_1e308.toml").write_text(eng)
    uav = rebase(shipped("assets/aircraft/uav_tilt_trirotor.toml"))
    uav = replace_once(uav, '"' + UP + 'assets/components/engine_si41_gasoline.toml"', '"engine_stroke_1e308.toml"')
    (OUT / "uav_engine_stroke_1e308.toml").write_text(uav)
    s = rebase(shipped("scenes/uav_tilt_trirotor_isr.toml"))
    s = replace_once(s, '"' + UP + 'assets/aircraft/uav_tilt_trirotor.toml"', '"uav_engine_stroke_1e308.toml"')
    (OUT / "engine_stroke_1e308_scene.toml").write_text(s)
    case("engine_stroke_1e308", "an engine stroke_mm = 1e308 hung the engine fit",
         ["validate", "engine_stroke_1e308_scene.toml"], 1, ["engine_stroke_1e308.toml", "stroke_mm"])
    case("connect_closed_port", "run --connect to a closed port hung past 200 s",
         ["run", UP + "scenes/local_training.toml", "--connect", "rerun+http://127.0.0.1:9/proxy", "--set", "sim.max_time_s=5"],
         1, ["127.0.0.1:9"])
    case("scene_is_a_fifo", "a FIFO as the scene blocked forever", ["validate", "{fifo}"], 1, ["FIFO"])
    case("scene_is_dev_zero", "/dev/zero as a scene was read until memory ran out", ["validate", "/dev/zero"], 1, ["/dev/zero", "device"])
    case("csv_is_dev_urandom", "/dev/urandom as fit's CSV", ["fit", "/dev/urandom", "--inputs", "a", "--output", "y",
                                                             "--out", "{tmp}/m.json"], 1, ["/dev/urandom", "device"])
    s = kvny_scene("asset_is_dev_zero", "/dev/zero")
    case("asset_is_dev_zero", "/dev/zero as an aircraft asset", ["validate", s], 1, ["/dev/zero", "device"])
    s = rebase(shipped("scenes/quadrotor_30nm_1000m.toml"))
    s = replace_once(s, "dt_s = 0.2", "dt_s = 1e-5")
    (OUT / "quadrotor_dt_1e-5.toml").write_text(s)
    case("quadrotor_dt_1e-5", "a quadrotor at dt_s = 1e-5 grew ≈ 10 MB/s whatever the output rate",
         ["run", "quadrotor_dt_1e-5.toml", "--no-record"], 1, ["steps", "--max-ticks"])
    s = kvny_scene("dt_time_limit_38h", edits=[("[expect]", "[sim]\ndt_s = 1e-5\nmax_time_s = 604800.0\n\n[expect]")])
    case("dt_time_limit_38h", "the worst dt_s × max_time_s pair (≈ 38 h of run) started",
         ["validate", s], 1, ["steps", "--max-ticks"])

    # Outputs.
    case("metrics_to_dev_full", "--metrics /dev/full replaced the device with a regular file (as root)",
         ["run", UP + "scenes/local_training.toml", "--no-record", "--set", "sim.max_time_s=2", "--metrics", "/dev/full"],
         1, ["/dev/full", "not a regular file"])
    case("metrics_missing_folder", "a missing parent folder was created silently",
         ["run", UP + "scenes/local_training.toml", "--no-record", "--set", "sim.max_time_s=2", "--metrics", "{tmp}/no/such/m.json"],
         1, ["does not exist", "--mkdir"])
    s = kvny_scene("start_altitude_1e9_ft", edits=[('start = { at = "KVNY" }', 'start = { at = "KVNY", alt_ft = 1e9 }')])
    case("start_altitude_1e9_ft", "validate passed a start altitude of 1e9 ft that run cannot trim",
         ["validate", s], 1, ["route.start.alt_ft"])
    case("validate_empty_folder", "validate on an empty folder exited 0", ["validate", "{tmp}"], 1, ["no scene"])
    case("backtrace_env", "with RUST_BACKTRACE=1 a user error printed a stack trace",
         ["validate", "no_such_scene.toml"], 1, ["no_such_scene.toml"], env={"RUST_BACKTRACE": "1"})

    write_manifest()


def toml_str(s):
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


def write_manifest():
    lines = [
        "# The hostile-input corpus (issue 14), written by scripts/hostile_inputs.py: do not edit",
        "# by hand. Each case runs `voltwake ARGS` in this folder; `{tmp}` is a fresh temporary",
        "# folder, `{fifo}` a FIFO made there, `{large}` the folder of the large cases the script",
        "# writes with --large. `exit` is the expected exit status, `expect` the texts the output",
        "# must hold. Replayed by headless/tests/hostile.rs.",
        "",
    ]
    for c in CASES:
        lines.append("[[case]]")
        lines.append("name = " + toml_str(c["name"]))
        lines.append("what = " + toml_str(c["what"]))
        lines.append("args = [" + ", ".join(toml_str(a) for a in c["args"]) + "]")
        lines.append("exit = %d" % c["exit"])
        lines.append("expect = [" + ", ".join(toml_str(a) for a in c["expect"]) + "]")
        if c["env"]:
            lines.append("env = { " + ", ".join("%s = %s" % (k, toml_str(v)) for k, v in c["env"].items()) + " }")
        if c["large"]:
            lines.append("large = true")
        lines.append("")
    (OUT / "cases.toml").write_text("\n".join(lines))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--large", type=Path, help="write the large cases into this folder instead")
    a = ap.parse_args()
    if a.large:
        a.large.mkdir(parents=True, exist_ok=True)
        zip_bomb(a.large / "npz_zip_bomb.npz")
        rooftop_scene("npz_zip_bomb", "npz_zip_bomb.npz", out=a.large, absolute=True)
        return 0
    build()
    print("%d cases in %s" % (len(CASES), OUT.relative_to(REPO)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
