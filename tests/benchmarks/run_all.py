#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Runs every MPAR benchmark with modest defaults, collects their JSON and writes BENCHMARK.md.

    tests/benchmarks/run_all.py [--build-dir build/mpar] [--out BENCHMARK.md] [--only ID ...] [--list] [--render]

Each bench writes its figures with `--json FILE` (the AprilTag sweep with `--out FILE`) into
<build-dir>/benchmarks/<id>.json, its console output into <id>.log next to it. BENCHMARK.md records
the commit (and whether the tree had uncommitted changes), the machine, the load average before and
after, the date, and one section per bench with its tables and targets. DDS benches talk over
loopback only: ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST is exported for every bench.
A whole run took 5.1 minutes on the 2-core development machine (load average 0.5-2.4).

Standard library only (python3 >= 3.8).
"""
import argparse
import datetime
import json
import math
import os
import platform
import subprocess
import sys
import time

MAX_NOTES = 8  # per bench in BENCHMARK.md; the JSON keeps them all
REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# id, executable, arguments (JSON_FILE is replaced by the output path), timeout s, source file.
BENCHES = [
    ("apriltag_detector", "bench_apriltag_detector", ["--json", "JSON_FILE"], 300,
     "components/apriltag_detector/bench/bench_detector.cpp"),
    ("apriltag_detector_sweep", "bench_apriltag_detector_sweep", ["--out", "JSON_FILE", "--repeats", "3"], 900,
     "components/apriltag_detector/bench/bench_detector_sweep.cpp"),
    ("planar_pose", "bench_planar_pose", ["--json", "JSON_FILE"], 300, "components/planar_pose/bench/bench_pose.cpp"),
    ("planar_chain", "bench_planar_pipeline", ["--json", "JSON_FILE"], 300,
     "components/projection_planar/bench/bench_planar_pipeline.cpp"),
    ("projection_check", "bench_projection_check", ["--json", "JSON_FILE"], 300,
     "components/projection_check/bench/bench_projection_check.cpp"),
    ("projection_report", "bench_projection_report", ["--json", "JSON_FILE"], 300,
     "components/projection_report/bench/bench_projection_report.cpp"),
    ("bim_model", "bench_bim_model", ["--json", "JSON_FILE"], 300, "components/bim_model/bench/bench_bim_model.cpp"),
    ("renderer", "bench_renderer", ["--json", "JSON_FILE"], 300, "components/renderer/bench/bench_renderer.cpp"),
    ("sim_rig_planar", "bench_sim_rig", ["120", "--json", "JSON_FILE"], 300, "components/sim_rig/bench/bench_sim_rig.cpp"),
    ("sim_rig_corner", "bench_sim_rig", ["120", os.path.join(REPO, "params", "scene_corner.yaml"), "--json", "JSON_FILE"],
     300, "components/sim_rig/bench/bench_sim_rig.cpp"),
    ("projection_render", "bench_projection_render", ["100", "--json", "JSON_FILE"], 600,
     "components/projection_render/bench/bench_projection_render.cpp"),
    ("icp_tracker", "bench_icp_tracker", ["300", "3", "--json", "JSON_FILE"], 600,
     "components/icp_tracker/bench/bench_icp_tracker.cpp"),
    ("bag_writer", "mpar_bag_bench", ["--seconds", "10", "--background", "--level", "-3", "--json", "JSON_FILE",
                                      "--out", "MCAP_FILE"], 600, "components/bag/bench/bag_bench.cpp"),
    ("transport", "mpar_transport_bench", ["--frames", "150", "--json", "JSON_FILE"], 600,
     "components/runtime/bench/transport_bench.cpp"),
    ("planar_pipeline_composed", "mpar_planar_pipeline_bench", ["--frames", "900", "--json", "JSON_FILE"], 600,
     "tests/benchmarks/planar_pipeline_bench.cpp"),
    ("planar_pipeline_processes", "mpar_planar_pipeline_bench", ["--processes", "--frames", "900", "--json", "JSON_FILE"],
     600, "tests/benchmarks/planar_pipeline_bench.cpp"),
    ("corner_pipeline", "mpar_corner_pipeline_bench", ["--frames", "450", "--json", "JSON_FILE"], 600,
     "tests/benchmarks/corner_pipeline_bench.cpp"),
    ("record", "mpar_record_bench", ["--seconds", "20", "--json", "JSON_FILE", "--out", "MCAP_FILE"], 600,
     "tests/benchmarks/record_bench.cpp"),
    ("motion", "mpar_motion_bench", ["--realtime-seconds", "30", "--json", "JSON_FILE"], 900,
     "tests/benchmarks/motion_bench.cpp"),
]


def read_text(path):
    try:
        with open(path, encoding="utf-8") as f:
            return f.read()
    except OSError:
        return ""


def git(*args):
    r = subprocess.run(["git", "-C", REPO] + list(args), capture_output=True, text=True)
    return r.stdout.strip() if r.returncode == 0 else ""


def machine():
    cpu = next((line.split(":", 1)[1].strip() for line in read_text("/proc/cpuinfo").splitlines()
                if line.startswith("model name")), platform.processor() or "unknown")
    mem_kib = next((int(line.split()[1]) for line in read_text("/proc/meminfo").splitlines()
                    if line.startswith("MemTotal:")), 0)
    os_name = next((line.split("=", 1)[1].strip('"') for line in read_text("/etc/os-release").splitlines()
                    if line.startswith("PRETTY_NAME=")), platform.system())
    return {"cpu": cpu, "cores": os.cpu_count(), "memory_gib": mem_kib / 1048576.0, "kernel": platform.release(),
            "os": os_name}


def cmake_cache(build_dir, key):
    for line in read_text(os.path.join(build_dir, "CMakeCache.txt")).splitlines():
        if line.startswith(key + ":"):
            return line.split("=", 1)[1]
    return ""


def load_avg():
    return "%.2f / %.2f / %.2f" % os.getloadavg()


def fmt(v):
    """A cell: integers as they are, other numbers to about 3 significant digits, null as a dash."""
    if v is None:
        return "—"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            return "—"
        if v == int(v) and abs(v) < 1e6:
            return str(int(v))
        a = abs(v)
        if a >= 100:
            return "%.0f" % v
        if a >= 10:
            return "%.1f" % v
        if a >= 1:
            return "%.2f" % v
        return "%.3g" % v
    return str(v).replace(REPO + "/", "").replace("|", "\\|")


def md_table(columns, rows):
    out = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    out += ["| " + " | ".join(fmt(c) for c in row) + " |" for row in rows]
    return out


def sweep_report(data):
    """The AprilTag sweep's own JSON, reduced to the named configurations (the grid is in the file)."""
    def cell(cfg, part, key, sub=None):
        v = cfg[part].get(key)
        return v.get(sub) if isinstance(v, dict) and sub else v

    columns = ["settings", "photo tags found", "photo corner err vs edge fit px med / p95 / max", "photo ms median",
               "sim tags found", "sim corner err vs truth px med / p95 / max", "sim ms median"]
    rows, grid = [], 0
    for cfg in data.get("configs", []):
        if cfg["name"] in ("sweep", "contrast"):
            grid += 1
            continue
        label = cfg["name"]
        label += " (dec %s, sigma %s, contrast %d%s)" % (
            fmt(cfg["quad_decimate"]), fmt(cfg["quad_sigma_px"]), cfg["min_white_black_diff"],
            ", adaptive ..%s at %s px" % (fmt(cfg["quad_decimate_max"]), fmt(cfg["adaptive_min_tag_edge_px"]))
            if cfg["adaptive_decimation"] else "")
        fit = cfg["photos"].get("corner_err_vs_edge_fit_px", {})
        sim_err = cfg["sim"]["corner_err_px"]
        rows.append([label, "%d / %d" % (cfg["photos"]["found"], cfg["photos"]["expected"]),
                     "%s / %s / %s" % (fmt(fit.get("median")), fmt(fit.get("p95")), fmt(fit.get("max"))),
                     cell(cfg, "photos", "ms_per_image", "median"),
                     "%d / %d" % (cfg["sim"]["found"], cfg["sim"]["expected"]),
                     "%s / %s / %s" % (fmt(sim_err["median"]), fmt(sim_err["p95"]), fmt(sim_err["max"])),
                     cell(cfg, "sim", "ms_per_image", "median")])
    return {
        "description": "detector settings on the %d real photographs of components/apriltag_detector/test/data and the "
                       "simulator's %d experiment-3 views: tags found, corner error, time" %
                       (len(data.get("photos", [])), data.get("sim", {}).get("views", 0)),
        "settings": {"repeats": data.get("repeats"), "grid_configurations_in_json": grid},
        "tables": [{"title": "named configurations (the %d-point grid is in the JSON)" % grid, "columns": columns,
                    "rows": rows}],
        "targets": [], "notes": []}


def run_bench(build_dir, json_dir, bench, env):
    bench_id, exe, args, timeout_s, source = bench
    json_path = os.path.join(json_dir, bench_id + ".json")
    log_path = os.path.join(json_dir, bench_id + ".log")
    mcap_path = os.path.join(json_dir, bench_id + ".mcap")
    if os.path.exists(json_path):
        os.remove(json_path)
    cmd = [os.path.join(build_dir, "bin", exe)] + [
        json_path if a == "JSON_FILE" else mcap_path if a == "MCAP_FILE" else a for a in args]
    shown = " ".join([exe] + [("FILE.json" if a == "JSON_FILE" else "FILE.mcap" if a == "MCAP_FILE" else
                               os.path.relpath(a, REPO) if a.startswith(REPO) else a) for a in args])
    result = {"id": bench_id, "exe": exe, "command": shown, "source": source, "load_before": os.getloadavg()[0]}
    if not os.access(cmd[0], os.X_OK):
        result.update(rc=None, wall_s=0.0, error="%s is not built (cmake -DMPAR_BUILD_BENCHMARKS=ON, build "
                                                  "target %s)" % (cmd[0], exe))
        return result
    print("[%s] %s ..." % (datetime.datetime.utcnow().strftime("%H:%M:%S"), shown), flush=True)
    t0 = time.monotonic()
    with open(log_path, "w", encoding="utf-8") as log:
        try:
            rc = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT, env=env, timeout=timeout_s,
                                cwd=json_dir).returncode
        except subprocess.TimeoutExpired:
            rc = "timeout after %d s" % timeout_s
    result.update(rc=rc, wall_s=time.monotonic() - t0, load_after=os.getloadavg()[0])
    if os.path.exists(mcap_path):
        os.remove(mcap_path)
    try:
        with open(json_path, encoding="utf-8") as f:
            data = json.load(f)
        result["report"] = sweep_report(data) if exe == "bench_apriltag_detector_sweep" else data
    except (OSError, ValueError) as e:
        tail = read_text(log_path).splitlines()[-8:]
        result["error"] = "no JSON report (%s); last lines of %s:\n%s" % (e, log_path, "\n".join(tail))
    print("    exit %s, %.0f s%s" % (rc, result["wall_s"], "" if "report" in result else ", FAILED: " + result["error"]),
          flush=True)
    return result


def write_markdown(path, header, results):
    lines = ["# MPAR benchmarks", "",
             "Written by `tests/benchmarks/run_all.py` (do not edit by hand; rerun it). Each bench writes JSON "
             "(`--json FILE`); this file is made from those files. Wall-clock figures depend on the load of the "
             "machine, recorded below before and after the run and per bench; CPU-time columns do not.", ""]
    lines += md_table(["", ""], [[k, v] for k, v in header])
    lines += ["", "## Summary", ""]
    summary = []
    for r in results:
        rep = r.get("report", {})
        targets = rep.get("targets", [])
        met = sum(1 for t in targets if t.get("met"))
        if "report" not in r:
            outcome = "**FAILED** (exit %s)" % r.get("rc")
        else:
            outcome = "ok" if r.get("rc") == 0 else "report written, exit %s" % r.get("rc")
        summary.append(["[%s](#%s)" % (r["id"], r["id"]), "`%s`" % r["command"], "%.0f" % r["wall_s"],
                        "%.2f" % r["load_before"], outcome, "%d of %d met" % (met, len(targets)) if targets else "—"])
    lines += md_table(["bench", "command", "wall s", "load (1 min) at start", "result", "targets"], summary)
    for r in results:
        lines += ["", "## %s" % r["id"], ""]
        lines.append("`%s` (source `%s`)%s" % (r["command"], r["source"],
                                               "" if r.get("rc") == 0 else "; exit code %s" % r.get("rc")))
        if "report" not in r:
            lines += ["", "**Failed:** " + r.get("error", "").replace("\n", "  \n"), ""]
            continue
        rep = r["report"]
        lines += ["", rep.get("description", "") + "."]
        settings = rep.get("settings", {})
        if settings:
            lines += ["", "Settings: " + ", ".join("%s %s" % (k, fmt(v)) for k, v in settings.items()) + "."]
        for table in rep.get("tables", []):
            lines += ["", "**%s**" % table["title"], ""]
            lines += md_table(table["columns"], table["rows"])
        if rep.get("targets"):
            lines += ["", "**Targets**", ""]
            lines += md_table(["target", "measured", "limit", "met"],
                              [[t["name"], "%s %s" % (fmt(t["measured"]), t["unit"]),
                                "%s %s %s" % (t["op"], fmt(t["limit"]), t["unit"]), "yes" if t["met"] else "**no**"]
                               for t in rep["targets"]])
        notes = rep.get("notes", [])
        if notes:
            lines.append("")
            lines += ["- " + n for n in notes[:MAX_NOTES]]
            if len(notes) > MAX_NOTES:
                lines.append("- … %d more in `%s.json`" % (len(notes) - MAX_NOTES, r["id"]))
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tmp, path)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build-dir", default=os.path.join(REPO, "build", "mpar"))
    p.add_argument("--out", default=os.path.join(REPO, "BENCHMARK.md"))
    p.add_argument("--only", nargs="+", metavar="ID", help="run only these benches (ids from --list)")
    p.add_argument("--list", action="store_true", help="print the bench ids and commands, run nothing")
    p.add_argument("--render", action="store_true",
                   help="rewrite --out from the last run's <build-dir>/benchmarks/run.json, run nothing")
    a = p.parse_args()
    ids = [b[0] for b in BENCHES]
    if a.list:
        for b in BENCHES:
            print("%-28s %s %s" % (b[0], b[1], " ".join(b[2])))
        return 0
    unknown = [i for i in (a.only or []) if i not in ids]
    if unknown:
        print("unknown bench id(s) %s; known: %s" % (", ".join(unknown), ", ".join(ids)), file=sys.stderr)
        return 2
    build_dir = os.path.abspath(a.build_dir)
    if not os.path.isdir(os.path.join(build_dir, "bin")):
        print("%s/bin does not exist: configure and build with -DMPAR_BUILD_BENCHMARKS=ON first" % build_dir,
              file=sys.stderr)
        return 2
    json_dir = os.path.join(build_dir, "benchmarks")
    os.makedirs(json_dir, exist_ok=True)
    run_file = os.path.join(json_dir, "run.json")
    if a.render:
        with open(run_file, encoding="utf-8") as f:
            run = json.load(f)
        write_markdown(a.out, run["header"], run["results"])
        print("wrote %s from %s" % (a.out, run_file))
        return 0
    env = dict(os.environ)
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"  # loopback only, always
    env.setdefault("ROS_DOMAIN_ID", "77")  # away from the default domain 0 and the tests' 100+

    selected = [b for b in BENCHES if not a.only or b[0] in a.only]
    started = datetime.datetime.utcnow()
    load_before = load_avg()
    commit = git("rev-parse", "HEAD") or "unknown"  # at the start: the tree the run measures
    subject = git("log", "-1", "--format=%s")[:80]
    status = git("status", "--porcelain", "--untracked-files=no")
    results = [run_bench(build_dir, json_dir, b, env) for b in selected]
    finished = datetime.datetime.utcnow()
    m = machine()
    header = [
        ("commit", "`%s` (%s)" % (commit, subject)),
        ("uncommitted changes", "yes: %d tracked files modified when the run started" % len(status.splitlines())
         if status else "no"),
        ("date (UTC)", "%s to %s (%.1f min)" % (started.strftime("%Y-%m-%d %H:%M:%S"), finished.strftime("%H:%M:%S"),
                                                (finished - started).total_seconds() / 60.0)),
        ("machine", "%s, %d cores, %.1f GiB memory" % (m["cpu"], m["cores"], m["memory_gib"])),
        ("system", "%s, kernel %s" % (m["os"], m["kernel"])),
        ("build", "%s, %s (%s)" % (cmake_cache(build_dir, "CMAKE_BUILD_TYPE") or "?",
                                   cmake_cache(build_dir, "CMAKE_CXX_COMPILER") or "?", build_dir)),
        ("load average (1 / 5 / 15 min)", "before %s, after %s" % (load_before, load_avg())),
        ("environment", "ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST, ROS_DOMAIN_ID=%s" % env["ROS_DOMAIN_ID"]),
    ]
    if a.only:
        header.append(("selection", "only " + ", ".join(a.only) + " (`--only`)"))
    with open(run_file, "w", encoding="utf-8") as f:
        json.dump({"header": header, "results": results}, f, indent=1)
    write_markdown(a.out, header, results)
    print("wrote %s (JSON and logs in %s)" % (a.out, json_dir))
    return 0 if all("report" in r for r in results) else 1


if __name__ == "__main__":
    sys.exit(main())
