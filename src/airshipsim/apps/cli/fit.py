"""``airshipsim fit``: parameter estimation from a TOML configuration or a bundled calibration."""

from __future__ import annotations

from pathlib import Path

import typer

from airshipsim.apps.cli.common import allow_option, app, enable_compilation_cache, fail

FIT_CASES = ("seed000-push", "seed000-spin", "seed000-wall")


@app.command()
def fit(
    target: str = typer.Argument(
        ..., help=f"A fit configuration (.toml) or a bundled calibration: {', '.join(FIT_CASES)}."
    ),
    method: str = typer.Option(
        None, help="gradient (least squares, JAX Jacobians) or grid; default the config's."
    ),
    as_coded: bool = typer.Option(
        None,
        "--as-coded/--library",
        help="Bundled calibrations: the paper code's Euler step and apparent mass, or the "
        "library's RK4 and potential-flow added mass (default: as coded for the wall only).",
    ),
    json_output: bool = typer.Option(False, "--json", help="Print the result as JSON."),
    report: Path = typer.Option(None, help="Write tables and figures to this folder."),
    allow: list[Path] = allow_option(),
) -> None:
    """Estimate parameters; print estimates, 95 % confidence intervals and the cost.

    Examples: airshipsim fit seed000-wall --method grid --json;
    airshipsim fit examples/fit_seed000_push.toml --allow src/airshipsim/data
    --report out/push
    """
    import json
    import warnings

    from airshipsim.analysis.estimation_report import write_report
    from airshipsim.atomic import write_text_atomic

    if method is not None and method not in ("gradient", "grid"):
        fail(f"--method {method}: choose gradient or grid")
    enable_compilation_cache()
    json_file = None
    with warnings.catch_warnings(record=True):
        warnings.simplefilter("always")
        if target.endswith(".toml"):
            from airshipsim.analysis.fit_config import ConfigError, load_fit_config, run_fit_config

            if as_coded is not None:
                flag = "--as-coded" if as_coded else "--library"
                fail(
                    f"{target}: {flag} applies to the bundled calibrations only; a fit "
                    "configuration sets its integrator with its integrator key and its model in "
                    "its tables"
                )
            try:
                config = load_fit_config(target, allow=allow)
                if method is not None and method != config.method:
                    fail(f"{target}: --method {method} differs from the file's {config.method!r}")
                result, grid = run_fit_config(config)
            except ConfigError as exc:
                fail(str(exc))
            json_file, report = config.json, report or config.report
        elif target in FIT_CASES:
            from airshipsim.papers.cases.seed000_calibration import calibrate

            result, grid = calibrate(target, method or "gradient", as_coded)
        else:
            fail(f"{target}: neither a .toml configuration nor one of {list(FIT_CASES)}")
    numbers = {"target": target, **result.as_dict()}
    if report is not None:
        try:
            figures, _ = write_report(result, report, grid)
        except OSError as exc:
            fail(f"--report {report}: {exc}")
        numbers["figures"] = {k: str(v) for k, v in figures.items()}
    text = json.dumps(numbers, indent=2)
    if json_file is not None:
        write_text_atomic(json_file, text + "\n")
    if json_output:
        typer.echo(text)
    else:
        for name, value, (lo, hi) in zip(
            result.names, result.estimate, result.interval, strict=True
        ):
            typer.echo(f"{name} = {value:.6g}  (95 %: {lo:.6g} .. {hi:.6g})")
        typer.echo(f"cost = {result.cost:.6g} ({result.n_residuals} residuals, {result.method})")
        for note in result.warnings:
            typer.echo(f"warning: {note}")
    if not result.success:
        raise typer.Exit(1)
