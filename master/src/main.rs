//! `dht-master`: co-simulate DhtPlant.fmu with a controller FMU over WLTC
//! class 3b through the FMI 2.0 or 3.0 C ABI; see `dht-master --help`.

use master::cosim::{self, ParamValue};
use master::cycle::{load_cycle, Cycle};
use master::{default_path, parse_window, run, ssv, Options, RunConfig};
use std::path::PathBuf;
use std::process::ExitCode;

const HELP: &str = "\
dht-master: native co-simulation master for the DHT FMUs (FMI 2.0 or 3.0 Co-Simulation, C ABI)

Loads DhtPlant.fmu and a controller FMU, connects them by name
(docs/interface.md), runs WLTC class 3b (data/wltc_class3b.csv, checksum
checked) at 10 ms and writes, like dht-harness run:
  <out>/<name>.csv           '#' comment lines (what the file is, then the provenance block below,
                             then '# units: ...' with the unit of each column), the header line of
                             FMI names, then every output of both FMUs and v_target at every step;
                             pandas.read_csv(path, comment='#') and dht_harness.report.outputs.read_csv read it
  <out>/<name>.metrics.json  the metrics of `dht-harness run` (E-to-H events, jerk, slip work, switch
                             time, max acceleration, summary, speed band, positive tractive energy,
                             the whole drive), the FMU files, the parameter files (plant_preset,
                             controller_preset: file, name, SHA-256, values), the explicit start
                             values, and the block \"provenance\": created_utc, host, command, argv,
                             working_directory, versions (dht-master), fmus (plant and controller:
                             file, sha256, guid, model_name, generation_tool, start_values that
                             differ from the FMU's defaults with value, default, unit and source),
                             cycle (name, source, file and samples SHA-256), experiment (step size,
                             stop time, window, output interval, exchange order), warnings
Both files are written to a temporary file and renamed into place when complete.

USAGE:
    dht-master run [OPTIONS]
    dht-master serve
    dht-master --help | --version

OPTIONS (run):
    --plant <FMU>                 plant FMU (default: dist/DhtPlant.fmu)
    --controller <FMU>            controller FMU (default: dist/DhtCoordinatedController.fmu)
    --fmi-version <2|3>           FMI version of the default FMUs (3: dist/fmi3/DhtPlant.fmu and
                                  dist/fmi3/DhtCoordinatedController.fmu); an FMU given by path is
                                  run through the version of its modelDescription (fmiVersion), and
                                  one of another version than --fmi-version is refused
    --cycle <CSV>                 own speed trace (columns time_s, speed_kmh) instead of WLTC class 3b
    --window <T0:T1>              record only T0..T1 s (the run starts at t = 0 with the plant at
                                  rest and is cropped afterwards; metrics of the events starting
                                  inside the window)
    --out <DIR>                   output folder (default: results)
    --name <NAME>                 output stem (default: the controller file's stem)
    --plant-params <FILE_OR_NAME> SSP 1.0 parameter-value file (.ssv) whose values are set as plant
                                  start values before initialization, or the name of a preset of
                                  the packaging tool (ideal, realistic: dist/presets/<name>.ssv, else
                                  the harness's copy); checked against the plant's modelDescription
                                  (names, types, min/max) before the run
    --plant-param <NAME=VALUE>    plant start value set before initialization (repeatable; wins
                                  over --plant-params)
    --controller-params <FILE_OR_NAME>
                                  SSP 1.0 parameter-value file (.ssv) of controller start values, or
                                  the name of a shipped profile (DhtCoordinatedController-paper,
                                  DhtCoordinatedController-default: dist/presets/<name>.ssv, else the
                                  harness's copy); checked against the controller's modelDescription
                                  before the run
    --controller-param <NAME=VALUE>
                                  controller start value set before initialization (repeatable; wins
                                  over --controller-params)
    --jacobi                      exchange values Jacobi-style like fmpy.ssp.simulate_ssp (both FMUs
                                  step from the last communication point's values, v_target(t_k) as in
                                  Gauss-Seidel; dht-harness --jacobi)
    --no-csv                      skip the CSV of the recording
    --fmu-debug                   instantiate the FMUs with loggingOn (messages on stderr with DHT_FMU_LOG=1)
    -q, --quiet                   print nothing but errors

SERVE:
    dht-master serve reads one JSON request per line on stdin (FMU paths, start values, cycle,
    window, exchange order) and answers each with one JSON line on stdout: the metrics document
    of `run` or status \"failed\" with the message. The FMUs of a plant/controller pair are
    loaded once and their instances reused with fmi2Reset; a failed request frees them.
    `dht-harness study` starts one per Dask worker (engine = \"native\"). A request (only
    plant and controller required):
        {\"id\": 7, \"plant\": \"/abs/DhtPlant.fmu\", \"controller\": \"/abs/DhtCoordinatedController.fmu\",
         \"cycle\": null, \"window\": [590.0, 620.0], \"jacobi\": false, \"h\": 0.01,
         \"plant_values\": {\"m\": 1800.0}, \"controller_values\": {\"m_veh\": 1800.0},
         \"paper_event\": true, \"fresh\": false}
    cycle null: WLTC class 3b, else a trace CSV; window [T0, T1]: simulated from 0 to T1 + h,
    evaluated T0..T1; paper_event false: no paper's event; fresh true: new instances. Event
    replay: \"checkpoint_s\": T (in 0..T0), \"state_dir\": DIR (optional), and the tunable values
    \"tune_plant_values\" / \"tune_controller_values\" set after the states are restored.
    The reply: {\"id\": 7, \"status\": \"ok\", \"metrics\": {...}, \"engine_stalls\": 0, \"cosim_s\": ..,
    \"setup_s\": .., \"reused\": true, \"start\": \"t0\"} or {\"id\": 7, \"status\": \"failed\",
    \"message\": \"...\"}. Every key: master/src/serve.rs and master/README.md.

EXIT STATUS:
    0 done; 2 bad arguments or input (an unknown option, a broken or undrivable --cycle trace,
    a parameter file or start value that does not fit the FMU, a controller given as --plant or
    the plant as --controller), before any run; 1 the run failed
    (an FMU refused a call or a step; the message names it).

Benchmarks: `cargo bench -p master` (see master/BENCHMARKS.md).
";

fn parse_param(s: &str) -> Result<(String, ParamValue), String> {
    let (k, v) = s.split_once('=').ok_or_else(|| format!("parameter override {s:?} is not NAME=VALUE"))?;
    Ok((k.trim().to_string(), ParamValue::parse(v).map_err(|e| format!("parameter override {s:?}: {e}"))?))
}

/// The parsed `run` arguments: the configuration, quiet, the `--plant-params`
/// and `--controller-params` values.
fn parse_run(args: &[String]) -> Result<(RunConfig, bool, [Option<String>; 2]), String> {
    let (mut explicit, mut fmi_version) = ([false; 2], None);
    let mut cfg = RunConfig {
        plant: default_path("dist/DhtPlant.fmu"),
        controller: default_path("dist/DhtCoordinatedController.fmu"),
        cycle: None,
        window: None,
        out: PathBuf::from("results"),
        name: None,
        write_csv: true,
        options: Options::default(),
        plant_preset: None,
        controller_preset: None,
        argv: std::env::args().collect(),
    };
    let mut quiet = false;
    let (mut plant_params, mut controller_params) = (None, None);
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let (key, inline) = match a.split_once('=') {
            Some((k, v)) if k.starts_with("--") => (k, Some(v.to_string())),
            _ => (a.as_str(), None),
        };
        let mut value = || -> Result<String, String> {
            inline.clone().or_else(|| it.next().cloned()).ok_or_else(|| format!("{key} needs a value"))
        };
        match key {
            "--plant" => (cfg.plant, explicit[0]) = (PathBuf::from(value()?), true),
            "--controller" => (cfg.controller, explicit[1]) = (PathBuf::from(value()?), true),
            "--fmi-version" => fmi_version = Some(parse_fmi_version(&value()?)?),
            "--cycle" => cfg.cycle = Some(PathBuf::from(value()?)),
            "--window" => cfg.window = Some(parse_window(&value()?)?),
            "--out" => cfg.out = PathBuf::from(value()?),
            "--name" => cfg.name = Some(value()?),
            "--plant-params" => plant_params = Some(value()?),
            "--plant-param" => cfg.options.plant_params.push(parse_param(&value()?)?),
            "--controller-params" => controller_params = Some(value()?),
            "--controller-param" => cfg.options.controller_params.push(parse_param(&value()?)?),
            "--no-csv" => cfg.write_csv = false,
            "--no-plots" => {} // accepted for command-line compatibility with dht-harness
            "--fmu-debug" => cfg.options.debug_logging = true,
            "--jacobi" => cfg.options.jacobi = true,
            "-q" | "--quiet" => quiet = true,
            other => return Err(format!("unknown argument {other:?} (see --help)")),
        }
    }
    if let Some(v) = fmi_version {
        select_fmi_version(&mut cfg, v, explicit)?;
    }
    Ok((cfg, quiet, [plant_params, controller_params]))
}

fn parse_fmi_version(s: &str) -> Result<host::FmiVersion, String> {
    match s {
        "2" | "2.0" => Ok(host::FmiVersion::V2),
        "3" | "3.0" => Ok(host::FmiVersion::V3),
        _ => Err(format!("--fmi-version {s:?}: 2 or 3")),
    }
}

/// `--fmi-version`: the default FMUs of that version (dist/fmi3/ for 3);
/// an FMU given by path must be of that version.
fn select_fmi_version(cfg: &mut RunConfig, v: host::FmiVersion, explicit: [bool; 2]) -> Result<(), String> {
    let dir = if v == host::FmiVersion::V3 { "dist/fmi3" } else { "dist" };
    for (path, given, stem) in
        [(&mut cfg.plant, explicit[0], "DhtPlant"), (&mut cfg.controller, explicit[1], "DhtCoordinatedController")]
    {
        if !given {
            *path = default_path(&format!("{dir}/{stem}.fmu"));
        } else if path.exists() {
            let found = ssv::fmu_version(path)?;
            if found != v {
                return Err(format!("{}: an FMI {found} FMU, not FMI {v} as --fmi-version asks", path.display()));
            }
        }
    }
    Ok(())
}

/// The input files and values checked before the run (an error is exit
/// status 2, as for a bad argument): the drive cycle (returned, read once),
/// a parameter file that does not fit the plant or the controller (its
/// values then become the preset), start values of the wrong type or
/// outside the bounds.
fn check_inputs(cfg: &mut RunConfig, [plant_params, controller_params]: [Option<String>; 2]) -> Result<Cycle, String> {
    let cycle = load_cycle(cfg.cycle.as_deref())?;
    if let Some(p) = plant_params {
        cfg.plant_preset = Some(ssv::load(&p, &cfg.plant)?);
    }
    if let Some(p) = controller_params {
        cfg.controller_preset = Some(ssv::load_controller(&p, &cfg.controller)?);
    }
    // the roles from the model descriptions, before anything runs: a controller given as the plant
    // (or the plant as the controller) would otherwise only show at the evaluation after the run
    let file = |p: &std::path::Path| p.file_name().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    cosim::check_roles(
        &ssv::fmu_variables(&cfg.plant)?,
        &ssv::fmu_variables(&cfg.controller)?,
        &file(&cfg.plant),
        &file(&cfg.controller),
    )?;
    for (fmu, values) in [(&cfg.plant, &cfg.options.plant_params), (&cfg.controller, &cfg.options.controller_params)] {
        if values.is_empty() {
            continue;
        }
        let model = fmu.file_stem().and_then(|s| s.to_str()).unwrap_or("the FMU");
        ssv::fmu_variables(fmu).and_then(|vars| cosim::check_start_values(&vars, values, model))?;
    }
    Ok(cycle)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        None | Some("-h") | Some("--help") | Some("help") => {
            print!("{HELP}");
            if args.is_empty() {
                return ExitCode::from(2);
            }
            return ExitCode::SUCCESS;
        }
        Some("-V") | Some("--version") => {
            println!("dht-master {}", env!("CARGO_PKG_VERSION"));
            return ExitCode::SUCCESS;
        }
        Some("run") => {}
        Some("serve") => {
            if args[1..].iter().any(|a| a == "-h" || a == "--help") {
                print!("{HELP}");
                return ExitCode::SUCCESS;
            }
            if args.len() > 1 {
                eprintln!("dht-master: error: serve takes no arguments (requests come on stdin)");
                return ExitCode::from(2);
            }
            return match master::serve::serve_stdio() {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("dht-master: error: serve: {e}");
                    ExitCode::from(1)
                }
            };
        }
        Some(other) => {
            eprintln!("dht-master: error: unknown command {other:?} (see --help)");
            return ExitCode::from(2);
        }
    }
    if args[1..].iter().any(|a| a == "-h" || a == "--help") {
        print!("{HELP}");
        return ExitCode::SUCCESS;
    }
    let (mut cfg, quiet, param_files) = match parse_run(&args[1..]) {
        Ok(x) => x,
        Err(e) => {
            eprintln!("dht-master: error: {e}");
            return ExitCode::from(2);
        }
    };
    let cycle = match check_inputs(&mut cfg, param_files) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("dht-master: error: {e}");
            return ExitCode::from(2);
        }
    };
    match run(&cfg, &cycle) {
        Ok(out) => {
            if !quiet {
                println!("{}", out.summary);
                println!("  results in {}", std::path::absolute(&cfg.out).unwrap_or(cfg.out.clone()).display());
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("dht-master: error: {e}");
            ExitCode::from(1)
        }
    }
}
