"""``oceanchat vehicle ...`` commands: presets, open-loop manoeuvres, planning-model identification.

Angles are degrees on the command line; everything inside is radians. Out-of-range values raise
:class:`~oceanchat.core.errors.ParameterRangeError`, which the CLI prints as one line (exit code 2).
"""

from __future__ import annotations

import json
import math

import typer

from oceanchat.vehicle.presets import list_presets, load_preset


def register(app: typer.Typer) -> None:
    """Attach the ``vehicle`` sub-app to the top-level ``oceanchat`` app."""
    vehicle = typer.Typer(name="vehicle", help="AUV models: presets, manoeuvres, planning model.",
                          no_args_is_help=True)

    @vehicle.command("presets")
    def presets_cmd(as_json: bool = typer.Option(False, "--json", help="print JSON")) -> None:
        """List the vehicle presets and their main figures."""
        rows = []
        for name in list_presets():
            p = load_preset(name)
            rows.append({
                "name": p.name, "length_m": p.length_m, "diameter_m": p.diameter_m, "mass_kg": round(p.mass_kg, 3),
                "max_rpm": p.max_rpm, "cruise_rpm": p.cruise_rpm, "max_fin_deg": round(p.max_fin_deg, 3),
                "cruise_speed_m_s": p.cruise_speed_m_s, "max_speed_m_s": p.max_speed_m_s,
                "depth_rating_m": p.depth_rating_m,
            })
        if as_json:
            typer.echo(json.dumps(rows))
            return
        for r in rows:
            typer.echo(
                f"{r['name']:<10} L {r['length_m']} m, D {r['diameter_m']} m, {r['mass_kg']} kg, "
                f"max {r['max_rpm']:g} rpm, fins ±{r['max_fin_deg']:g} deg, cruise {r['cruise_speed_m_s']} m/s "
                f"at {r['cruise_rpm']:g} rpm, depth rating {r['depth_rating_m']:g} m"
            )

    @vehicle.command("maneuver")
    def maneuver_cmd(
        preset: str = typer.Option("remus100", "--preset", help="vehicle preset"),
        rpm: float = typer.Option(..., "--rpm", help="propeller speed (rpm)"),
        rudder: float = typer.Option(0.0, "--rudder", help="rudder angle (deg, + = starboard turn)"),
        stern: float = typer.Option(0.0, "--stern", help="stern-plane angle (deg, + = bow down)"),
        duration: float = typer.Option(300.0, "--duration", help="duration (s)"),
        current_speed: float = typer.Option(0.0, "--current-speed", help="current speed (m/s)"),
        current_dir: float = typer.Option(0.0, "--current-dir", help="current direction, towards (deg from north)"),
        as_json: bool = typer.Option(False, "--json", help="print JSON"),
    ) -> None:
        """Open-loop manoeuvre from rest with constant rudder, stern plane and rpm."""
        from oceanchat.vehicle.maneuver import run_maneuver

        res = run_maneuver(preset, rpm, rudder, stern_deg=stern, duration_s=duration,
                           current_speed_m_s=current_speed, current_dir_deg=current_dir)
        if as_json:
            typer.echo(json.dumps(res.to_dict()))
            return
        d = "none (no turn)" if res.turning_diameter_m is None else f"{res.turning_diameter_m:.2f} m"
        n, e, z = res.final_position_ned_m
        typer.echo(
            f"{res.preset}: {res.rpm:g} rpm, rudder {res.rudder_deg:g} deg, stern {res.stern_deg:g} deg, "
            f"{res.duration_s:g} s [{res.status}]\n"
            f"  steady surge {res.steady_surge_m_s:.3f} m/s, yaw rate {math.degrees(res.steady_yaw_rate_rad_s):.2f} deg/s, "
            f"turning diameter {d}\n"
            f"  final position N {n:.1f} m, E {e:.1f} m, depth {z:.1f} m"
        )

    @vehicle.command("identify")
    def identify_cmd(
        preset: str = typer.Option("remus100", "--preset", help="vehicle preset"),
        rpm: float = typer.Option(None, "--rpm", help="propeller speed (rpm); default: cruise rpm"),
        as_json: bool = typer.Option(False, "--json", help="print JSON"),
    ) -> None:
        """Identify the unicycle planning model (speed, min turn radius, max yaw rate) by simulation."""
        from oceanchat.vehicle.maneuver import identify_planning_model

        pm = identify_planning_model(preset, rpm)
        if as_json:
            typer.echo(json.dumps(pm.to_dict()))
            return
        typer.echo(
            f"{pm.preset} at {pm.rpm:g} rpm: cruise {pm.cruise_speed_m_s:.3f} m/s, "
            f"min turn radius {pm.min_turn_radius_m:.2f} m, max yaw rate {math.degrees(pm.max_yaw_rate_rad_s):.2f} deg/s"
        )

    app.add_typer(vehicle, name="vehicle")
