"""The nozzle study's README.md, written from its ``results.json``: the tables and "what the
numbers show" with the measured numbers filled in. ``run.py`` calls it after a study;

    python validation/nozzle/report.py        # rewrite README.md from the committed results.json

rewrites the README alone (after an edit of the text here) without rerunning anything."""

from __future__ import annotations

import json
import math
from typing import Any

from study import CASES, HERE, PAPER_TEXT, TARGETS


def fmt(value: Any, spec: str = ".3g") -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, float) and not math.isfinite(value):
        return "nan"
    return format(value, spec)


def pct(value: Any) -> str:
    return "null" if value is None else f"{100 * value:.3g}%"



def readme(output: dict[str, Any]) -> str:
    cases = output["cases"]
    sub, sup, shock = (cases[n] for n in CASES)
    lines = [
        "# Quasi-1D nozzle (paper section 6.1, Figs. 4-5, and a normal shock)",
        "",
        "```bash",
        "python validation/nozzle/run.py                # cases, convergence, variants",
        "python validation/nozzle/run.py --no-variants  # skip \"what was tried\"",
        "```",
        "",
        "`run.py` runs `cases/nozzle_subsonic.toml`, `cases/nozzle_supersonic.toml` and "
        "`cases/nozzle_shock.toml` as they stand with `throughflow.run` (what `throughflow run "
        "CASE` runs), then the convergence study and the variants, and writes this file, "
        f"`results.json` and the figures. It took {output['wall_seconds_total']:.0f} s "
        f"({output['threads']} threads). This file is generated: rerun the script rather than "
        "edit it.",
        "",
        "The cases: nondimensional p0 = T0 = R = L = 1, gamma = 1.4; the duct "
        "A(x) = 2 - (1 - cos(pi x / 0.5)) / 2 for x <= 0.5 L, 1 + 0.3 (1 - cos(pi (x - 0.5) / "
        "0.5)) / 2 beyond (inlet 2, throat 1, outlet 1.3, C1, constant in the zones); "
        "particles on a uniform lattice dx = 0.01 L (cell-centred), masses sigma dx "
        "(sigma = rho A, the core's linear density); the paper's settings: Bonet-Lok "
        "correction, artificial viscosity alpha = 1.5, beta = 2.5, no repulsive term, "
        "h = 4/3 of the particle spacing (adaptive, h = 4/3 m / sigma: at equal masses the "
        "steady spacing grows with u, to 2.4 dx at the subsonic throat); CFL 0.25. "
        "Subsonic inlet: total_inflow (p0, T0; p from the interior); supersonic inlet: "
        "supersonic_inflow (p0, T0, p of M = 2.5); subsonic outlet: prescribed_outflow "
        "(p_exit; density and velocity the particles' own, as the paper); supersonic outlet: "
        "supersonic_outflow. Initial state: the isentropic flow with another throat Mach "
        "number (0.6 for the exact 0.7; 1.5 for 1.679; 0.9, subsonic, for the choked shock "
        "case), never the exact solution.",
        "",
        "Errors are relative, over the fluid particles (not the zones) at the end, against the "
        "exact solution at each particle's position: RMS and max of (M - M_exact) / M_exact and "
        "of (p - p_exact) / p_exact. Steady: the mean pressure profile over the last "
        "flow-through time (int dx / u_exact) differs from the mean over the one before by "
        "less than 1e-4 of p everywhere (profiles interpolated by cubic splines onto the "
        "lattice's cell centres; `steady_fluctuation` is what remains of the ripple of "
        "particles passing fixed points, mostly interpolation across the throat, where p'' "
        "jumps).",
        "",
        "## Results",
        "",
        "| case | RMS error M | RMS error p | max error M | paper | target | steady "
        "(change) | run |",
        "|---|---:|---:|---:|---|---|---|---|",
    ]
    for name in CASES:
        r = cases[name]
        target = {"nozzle_subsonic": "< 0.3% both", "nozzle_supersonic": "< 1% M, < 0.3% p",
                  "nozzle_shock": "shock within 2 dx; post-shock p within 1%"}[name]
        state = "failed" if r.get("failed") else f"{r['t_end_flow_throughs']:.3g} flow-throughs"
        lines.append(f"| `{name}` | {pct(r.get('rms_error_mach'))} | "
                     f"{pct(r.get('rms_error_pressure'))} | {pct(r.get('max_error_mach'))} | "
                     f"{PAPER_TEXT[name]} | {target} | {fmt(r.get('steady'))} "
                     f"({fmt(r.get('steady_change'), '.2g')}) | {state} |")
    lines += ["", "Against the targets:", ""]
    for name in CASES:
        lines.append(f"- `{name}`: " + "; ".join(f"{k}: {v}"
                                                 for k, v in cases[name]["verdicts"].items()))
    lines += [
        "",
        "### The shock case",
        "",
        "| quantity | ours | exact | error |",
        "|---|---:|---:|---:|",
        f"| shock position (M falls through 1) | {fmt(shock.get('shock_position'), '.4f')} | "
        f"{shock['shock_position_exact']:.4f} | {fmt(shock.get('shock_position_error_dx'), '.2f')}"
        " dx |",
        f"| shock position (p crosses the mean of the exact p1, p2) | "
        f"{fmt(shock.get('shock_position_pressure_midpoint'), '.4f')} | "
        f"{shock['shock_position_exact']:.4f} | "
        f"{fmt(dx_error(shock, 'shock_position_pressure_midpoint'), '.2f')} dx |",
        f"| shock position (steepest pressure rise) | "
        f"{fmt(shock.get('shock_position_steepest_rise'), '.4f')} | "
        f"{shock['shock_position_exact']:.4f} | "
        f"{fmt(dx_error(shock, 'shock_position_steepest_rise'), '.2f')} dx |",
        f"| mean post-shock p, x in [{shock['post_shock_window'][0]:.3f}, 1] | | | "
        f"{pct(shock.get('post_shock_p_error'))} |",
        f"| exit p0 / inlet p0 | {shock['exit_total_pressure_ratio']:.4f} | "
        f"{shock['exit_total_pressure_ratio_exact']:.4f} | |",
        f"| throat Mach number | {shock['throat_mach']:.4f} | 1 | |",
        f"| RMS error M, p away from the shock (> 4h) | "
        f"{pct(shock.get('rms_error_mach_away_from_shock'))}, "
        f"{pct(shock.get('rms_error_pressure_away_from_shock'))} | | |",
        "",
        "The shock is spread over several particles, and in the supersonic part the particles "
        "are 3-5 dx apart (spacing ~ u at equal masses), so the three position estimates differ "
        "by a few dx; the summary's `shock_position` is the first (M = 1 crossing). The shock "
        "position is steady: over the last flow-through time it moved by "
        f"{fmt(shock.get('shock_position_std_last_flow_through'), '.2g')} (standard deviation).",
        "",
        "### Mass flux and budget",
        "",
        "| case | sigma u near the inlet face | near the outlet face | exact | particles through "
        "the faces per time (in, out) | budget error |",
        "|---|---:|---:|---:|---|---:|",
    ]
    for name in CASES:
        r = cases[name]
        lines.append(f"| `{name}` | {r['mass_flux_in']:.5f} | {r['mass_flux_out']:.5f} | "
                     f"{r['mass_flux_exact']:.5f} | {r['mass_flux_in_budget']:.5f}, "
                     f"{r['mass_flux_out_budget']:.5f} | {r['mass_budget_error']:.1e} |")
    lines += [
        "",
        "`mass_flux_in` / `mass_flux_out` are the mean of sigma u = rho u A over the particles "
        "within 2h of each face at the end (the SPH field); the budget columns are the zones' "
        "mass through the face per unit time over the last half of the run (particles times "
        "their masses). They differ where the inlet density settled away from the initial "
        "guess's: newborn particles copy the mass sigma_0 dx of the initial inflow zone, so "
        "their volumes m / sigma are sigma_0 / sigma times their spacing, a uniform factor the "
        "corrected SPH operators do not see. The budget error is the largest "
        "|(M(t) - M(0)) - (in - out)| / M(0) over the outputs.",
        "",
        "## Convergence",
        "",
        "The case files at dx / L = 0.02, 0.01, 0.005 (nothing else changed), and again with "
        "little artificial viscosity (subsonic: alpha 0.1, beta 0; supersonic: alpha 0, "
        "beta 2.5). Order: log2 of the ratio of successive RMS errors; LSQ: the slope of a "
        "least-squares line through log E against log dx.",
        "",
        "| case | series | dx / L | RMS M | order | RMS p | order | steady |",
        "|---|---|---:|---:|---:|---:|---:|---|",
    ]
    for name, series in output["convergence"].items():
        for kind in ("case settings", "low viscosity"):
            rows = series.get(kind, [])
            om = series.get(f"{kind} order", {}).get("rms_error_mach", {})
            op = series.get(f"{kind} order", {}).get("rms_error_pressure", {})
            for k, r in enumerate(rows):
                o_m = "" if k == 0 else fmt(om["pairwise"][k - 1], ".2f")
                o_p = "" if k == 0 else fmt(op["pairwise"][k - 1], ".2f")
                lines.append(f"| `{name}` | {kind} | {r['dx']:g} | {pct(r['rms_error_mach'])} "
                             f"| {o_m} | {pct(r['rms_error_pressure'])} | {o_p} | "
                             f"{fmt(r.get('steady'))} |")
            if rows:
                lines.append(f"| `{name}` | {kind} | LSQ | | **{fmt(om.get('lsq'), '.2f')}** | "
                             f"| **{fmt(op.get('lsq'), '.2f')}** | |")
    lines += ["", "The shock case at the same spacings:", "",
              "| dx / L | shock position | error | error / dx | post-shock p error | "
              "RMS M, p away from the shock |",
              "|---:|---:|---:|---:|---:|---|"]
    for r in output["shock_convergence"]:
        err = (None if r.get("shock_position") is None
               else r["shock_position"] - r["shock_position_exact"])
        lines.append(f"| {r['dx']:g} | {fmt(r.get('shock_position'), '.4f')} | "
                     f"{fmt(err, '+.4f')} | {fmt(r.get('shock_position_error_dx'), '+.2f')} | "
                     f"{pct(r.get('post_shock_p_error'))} | "
                     f"{pct(r.get('rms_error_mach_away_from_shock'))}, "
                     f"{pct(r.get('rms_error_pressure_away_from_shock'))} |")
    if output["variants"]:
        lines += ["", "## What was tried (one setting changed at a time)", "",
                  "| case | change | RMS M | RMS p | shock error / dx | post-shock p | exit p0 "
                  "| steady | failed |",
                  "|---|---|---:|---:|---:|---:|---:|---|---|"]
        for label, r in output["variants"].items():
            name, change = label.split(": ", 1)
            lines.append(f"| `{name}` | {change} | {pct(r.get('rms_error_mach'))} | "
                         f"{pct(r.get('rms_error_pressure'))} | "
                         f"{fmt(r.get('shock_position_error_dx'), '+.2f')} | "
                         f"{pct(r.get('post_shock_p_error'))} | "
                         f"{fmt(r.get('exit_total_pressure_ratio'), '.4f')} | "
                         f"{fmt(r.get('steady'))} | {fmt(r.get('failed'))} |")
    lines += ["", "## What the numbers show", ""] + findings(output) + [
        "",
        "## Files",
        "",
        "| file | contents |",
        "|---|---|",
        "| `results.json` | per case the summary's figures, the paper's and the target's, a "
        "verdict per target; the convergence series and orders; the shock series; the "
        "variants; versions, the sha256 of the `_core` library, `git describe`, date |",
        "| `nozzle_subsonic.png`, `nozzle_supersonic.png` | A, M and p / p0 against x / L at the "
        "end, SPH particles over the exact solution, zones shaded: as the paper's Figs. 4 and 5 |",
        "| `nozzle_shock.png` | the same for the shock case |",
        "| `convergence.png` | RMS errors in M and p against dx, both series, with order-1 and "
        "order-2 lines |",
        "",
        f"Measured {output['date']} with throughflow {output['version']} (core "
        f"{output['core_version']}, `_core.abi3.so` sha256 "
        f"`{output['core_library']['sha256'][:12]}...`, built "
        f"{output['core_library']['mtime']}, checkout `{output['git']}`). Numbers from another "
        "build may differ: compare the `core_library` hash in `results.json` first.",
        "",
    ]
    return "\n".join(lines)


def dx_error(r: dict[str, Any], key: str) -> float | None:
    value = r.get(key)
    return None if value is None else (value - r["shock_position_exact"]) / r["dx"]


def findings(output: dict[str, Any]) -> list[str]:
    """The paragraphs of 'what the numbers show', with the measured numbers filled in."""
    cases = output["cases"]
    sub, sup, shock = (cases[n] for n in CASES)
    conv = output["convergence"]
    low_sub = conv["nozzle_subsonic"].get("low viscosity", [])
    low_sup = conv["nozzle_supersonic"].get("low viscosity", [])
    variants = output["variants"]

    best_shock = "nozzle_shock: h = 1.0 spacing, alpha 1.0, beta 2.0"
    rows = conv["nozzle_subsonic"]["case settings"]
    order = conv["nozzle_subsonic"]["case settings order"]["rms_error_mach"]["lsq"] or 1.0
    finest = rows[-1]
    needed = finest["dx"] * (TARGETS["nozzle_subsonic"]["rms_error_mach"]
                             / finest["rms_error_mach"]) ** (1.0 / order)

    def variant(label: str, key: str) -> str:
        r = variants.get(label)
        return "not run" if r is None else pct(r.get(key))

    fixed_h = variants.get("nozzle_subsonic: fixed h = 4/3 dx (not adaptive)") or {}

    out = [
        f"- Where the error comes from. At the exit of the subsonic case the total pressure is "
        f"{sub['exit_total_pressure_ratio']:.4f} p0 and the total temperature "
        f"{sub['exit_total_temperature_ratio']:.4f} T0: the flow lost "
        f"{pct(1 - sub['exit_total_pressure_ratio'])} of its total pressure, and with p_exit "
        "prescribed that lowers the exit Mach number by about dp0/p0 / (gamma M^2) (3.4x "
        "the loss at M = 0.46), and with it the mass flow and the Mach number everywhere. The "
        "loss is made in the divergent part, where the flow decelerates, neighbours approach "
        "and the Monaghan-Gingold viscosity is on: its linear term alpha c h u_ab.r_ab / "
        "(r^2 + eta^2) acts on the smooth compression like a bulk viscosity ~ alpha c h, and "
        "its dissipation is an entropy rise, O(alpha h). In the convergent part (accelerating, "
        "viscosity off) p0 stays at 1 to a few 1e-4. The supersonic case decelerates in the "
        f"convergent part and loses {pct(1 - sup['exit_total_pressure_ratio'])} there.",
        f"- So with the paper's alpha = 1.5 the RMS error falls at first order with dx "
        f"(subsonic LSQ order "
        f"{fmt(conv['nozzle_subsonic']['case settings order']['rms_error_mach']['lsq'], '.2f')}"
        f" in M, supersonic "
        f"{fmt(conv['nozzle_supersonic']['case settings order']['rms_error_mach']['lsq'], '.2f')}"
        f"), and the subsonic target (0.3% in M) would need dx / L ~ {needed:.2g} at that "
        "order. With little "
        "viscosity the rest of the scheme converges at about second order: subsonic (alpha "
        "0.1, beta 0) " + ", ".join(f"{pct(r['rms_error_mach'])}" for r in low_sub)
        + " in M at dx / L = 0.02, 0.01, 0.005; supersonic (alpha 0, beta 2.5: the quadratic "
        "term alone, O(h^2) in smooth flow) "
        + ", ".join(f"{pct(r['rms_error_mach'])}" for r in low_sup) + ".",
        f"- What meets the smooth-flow targets at dx = 0.01 L: the supersonic case with alpha "
        f"0 (beta 2.5 kept): {variant('nozzle_supersonic: alpha 0, beta 2.5', 'rms_error_mach')}"
        f" in M, {variant('nozzle_supersonic: alpha 0, beta 2.5', 'rms_error_pressure')} in p. "
        f"The subsonic case does not at dx = 0.01 L with any alpha tried: alpha 0.1, beta 0 "
        f"gives {variant('nozzle_subsonic: alpha 0.1, beta 0', 'rms_error_mach')} in M (the "
        "throat region, where A'' jumps, and an undamped particle-scale ripple in the divergent "
        "part dominate then), and it needs dx = 0.005 L as well: "
        f"{variant('nozzle_subsonic: alpha 0.1, beta 0, dx = 0.005 L', 'rms_error_mach')} in M, "
        f"{variant('nozzle_subsonic: alpha 0.1, beta 0, dx = 0.005 L', 'rms_error_pressure')} "
        "in p. A viscosity switch (Morris & Monaghan 1997, Cullen & Dehnen 2010) would keep "
        "alpha for shocks and drop it in smooth compressions; the core has none.",
        "- h: a fixed h = 4/3 dx (the paper's words read literally) is worse: "
        + (f"{variant('nozzle_subsonic: fixed h = 4/3 dx (not adaptive)', 'rms_error_mach')} "
           "in M (subsonic)"
           + (f"; the run stops: {fixed_h.get('error', '').split(':')[0]}"
              if fixed_h.get("failed") else ""))
        + ": at the throat the particles are 2.4 dx apart and a particle then sees "
        "only its two nearest neighbours. h = 1.0 spacing (adaptive) is better than 4/3 "
        f"({variant('nozzle_subsonic: h = 1.0 spacing', 'rms_error_mach')} in M): the "
        "viscosity scales with h.",
        f"- The shock case: the shock stands {fmt(shock.get('shock_position_error_dx'), '+.2f')} "
        f"dx from the exact position (target 2 dx) and the post-shock pressure is off by "
        f"{pct(shock.get('post_shock_p_error'))} (target 1%). The post-shock error is the same "
        "dissipation in the subsonic divergent part after the shock (exit p0 "
        f"{shock['exit_total_pressure_ratio']:.4f} against the exact "
        f"{shock['exit_total_pressure_ratio_exact']:.4f} after the shock's own loss). "
        "Both improve with resolution (table above) and with h = 1 spacing and alpha 1, "
        f"beta 2: {variant(best_shock, 'post_shock_p_error')} post-shock p error, shock error "
        + fmt((variants.get(best_shock) or {}).get("shock_position_error_dx"), "+.2f") + " dx.",
        f"- Against the paper: supersonic {pct(sup['rms_error_mach'])} in M and "
        f"{pct(sup['rms_error_pressure'])} in p against its 3.2% and 0.8%; subsonic "
        f"{pct(sub['rms_error_mach'])} in M and {pct(sub['rms_error_pressure'])} in p against "
        "its \"< 1%\" in both: our supersonic case is better than the paper's, our "
        "subsonic Mach number is not (its pressure is just inside). The paper does not say how "
        "its h followed the particles (at the subsonic throat they are 2.4 dx apart), so we "
        "cannot tell where its lower subsonic error comes from.",
    ]
    return out


def main() -> int:
    output = json.loads((HERE / "results.json").read_text(encoding="utf-8"))
    (HERE / "README.md").write_text(readme(output), encoding="utf-8")
    print(f"wrote {HERE / 'README.md'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
