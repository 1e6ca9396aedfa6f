//! Command-line interface: subcommands and flags only, no logic.

use clap::{Arg, ArgAction, ArgMatches, Args, FromArgMatches, Parser, Subcommand};
use std::path::PathBuf;
use std::sync::LazyLock;
use vdyn::comfort::Axis;
use vdyn::integrate::Method;
use vdyn::output::HistoryFormat;
use vdyn::sweep::{AxisKind, SweepMethod};

/// Ride (vertical) dynamics of road vehicles: the 7-DOF full-vehicle model with nonlinear
/// suspension curves, over road obstacles.
#[derive(Debug, Parser)]
#[command(name = "vdyn", version, about, long_about = None)]
#[command(
    after_help = "Exit codes: 0 success, 1 failure (I/O, divergence), 2 bad input.\n\
    Example: vdyn run scenarios/hole_loaded.toml"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Simulate scenarios; write history.csv (or history.npy), summary.json and summary.csv per
    /// scenario.
    #[command(
        after_help = "Example:\n  vdyn run scenarios/hole_loaded.toml -o out\n  \
        writes out/hole_loaded/{history.csv,summary.json,summary.csv}\n  \
        vdyn run --history-format npy scenarios/hole_loaded.toml\n  \
        writes out/hole_loaded/history.npy instead of history.csv\n  \
        vdyn run scenarios/hole_loaded.toml --set run.speed_kmh=25 --set vehicle.sprung_mass=9000"
    )]
    Run(RunArgs),
    /// Validate a scenario without running it; print the resolved vehicle, equivalent linear
    /// rates, static equilibrium and the RK4 stability limit.
    #[command(after_help = "Examples:\n  vdyn check scenarios/hole_loaded.toml\n  \
        vdyn check scenarios/hole_loaded.toml --set vehicle.front.tire_stiffness=8e5")]
    Check(CheckArgs),
    /// Run a parameter sweep, in parallel: any numeric key of the scenario (--set) and the
    /// suspension stiffness and damping factors, in their Cartesian product.
    #[command(after_help = "Examples:\n  vdyn sweep --stiffness 0.7..1.3\n  \
        vdyn sweep --damping 0.7..1.3 --step 0.05\n  \
        vdyn sweep scenarios/hole_loaded.toml --set run.speed_kmh=10..80:5 --set vehicle.front.tire_stiffness=8e5,1e6,1.2e6\n  \
        vdyn sweep scenarios/hole_loaded.toml --set vehicle.sprung_mass=8000..10000:500 --stiffness 0.8,1.2\n  \
        vdyn sweep scenarios/hole_loaded.toml --front-stiffness 0.8,1.0,1.2 --rear-damping 0.5..1.5:0.25\n  \
        vdyn sweep --stiffness 0.7..1.3 --shard 0/4 -o shard0   (then: vdyn merge shard0 shard1 ...)\n  \
        vdyn sweep scenarios/iso8608_class_c_loaded.toml --method spectral --front-damping 0.5..2:0.1 --rear-damping 0.5..2:0.1")]
    Sweep(SweepArgs),
    /// Merge the shard files of a sweep (`shard-K-of-N.json`, written by `vdyn sweep --shard
    /// K/N`) into the sweep's sweep.csv and sweep.json.
    #[command(
        after_help = "Examples:\n  vdyn merge shards -o results                    (every shard-K-of-N.json in shards/)\n  \
        vdyn merge shard0 shard1 shard2 shard3 -o merged   (one directory per shard)\n  \
        vdyn merge shards/shard-0-of-2.json shards/shard-1-of-2.json"
    )]
    Merge(MergeArgs),
    /// Natural frequencies, damping ratios and mode shapes of the model linearised at its
    /// static equilibrium.
    #[command(after_help = "Example:\n  vdyn modes scenarios/hole_loaded.toml --json modes.json")]
    Modes(ModesArgs),
    /// Frequency response of the linearised model from road elevation to the DOFs, suspension
    /// deflections, tyre forces and the chassis acceleration at `[comfort] point`.
    #[command(after_help = "Examples:\n  vdyn frf scenarios/hole_loaded.toml\n  \
        vdyn frf scenarios/hole_loaded.toml --input wheel3 --fmin 0.5 --fmax 30 --points 200")]
    Frf(FrfArgs),
    /// ISO 2631-1 whole-body vibration of one acceleration column of a CSV file with a `t`
    /// column (a history, or a measured recording): weighted r.m.s., VDV, MTVV, crest factor,
    /// peak and the comfort reading.
    #[command(
        after_help = "Examples:\n  vdyn comfort out/hole_loaded/history.csv --column a_xp\n  \
        vdyn comfort out/hole_loaded/history.csv --column a_theta1 --axis roll --json roll.json\n  \
        vdyn comfort seat.csv --column az --rate 2000"
    )]
    Comfort(ComfortArgs),
    /// Figures (PNG and SVG) of runs, sweeps and suspension curves.
    #[command(
        subcommand,
        after_help = "Examples:\n  vdyn plot compare out/cobblestone_loaded_linear out/cobblestone_loaded_nonlinear\n  \
            vdyn plot sweep out/sweep\n  vdyn plot tradeoff out/sweep\n  vdyn plot curves scenarios/hole_loaded.toml"
    )]
    Plot(PlotCommand),
    /// The road a scenario drives: road.csv and road.json (r.m.s., ISO 8608 class and IRI of
    /// each track); --plot draws the profile and its PSD against the ISO 8608 classes.
    #[command(
        after_help = "Example:\n  vdyn road scenarios/iso8608_class_c_loaded.toml -o out --plot\n  \
        writes out/iso8608_class_c_loaded/{road.csv,road.json,road_profile.*,road_psd.*}"
    )]
    Road(RoadArgs),
    /// The spectral method on an ISO 8608 random road (`road.kind = "iso8608"`): r.m.s. of the
    /// DOFs, suspension travel, tyre loads (dynamic load coefficients) and comfort-point
    /// accelerations with their ISO 2631-1 weighted values, from the road's PSD and the
    /// frequency response of the model linearised at static equilibrium, without a run.
    #[command(
        after_help = "Example:\n  vdyn spectral scenarios/iso8608_class_c_loaded.toml -o out --plot\n  \
        writes out/iso8608_class_c_loaded/{spectral.json,spectral_psd.csv,spectral_psd.*}"
    )]
    Spectral(SpectralArgs),
    /// Welch power spectral densities of columns of a history (history.csv or history.npy) or
    /// of any CSV file with a uniform time column: psd.csv (one-sided, Hann window, 50 %
    /// overlap, mean removed per segment, in (unit)^2/Hz) and psd.json (rate, segment,
    /// resolution); the road columns z1..z4 also in m^2/(cycles/m) at --speed-kmh.
    #[command(
        after_help = "Examples:\n  vdyn run scenarios/iso8608_class_c_loaded.toml -o out\n  \
        vdyn psd out/iso8608_class_c_loaded/history.csv --column z1 --column a_driver_z --speed-kmh 60 --plot\n  \
        writes out/iso8608_class_c_loaded/{psd.csv,psd.json,psd.*,psd_spatial.*}\n  \
        vdyn psd recording.csv --time-column time --column acc_z --segment 2 -o acc_psd.csv"
    )]
    Psd(PsdArgs),
}

#[derive(Debug, Subcommand)]
pub enum PlotCommand {
    /// Overlay the histories of several runs (e.g. linear vs nonlinear, unloaded vs loaded).
    #[command(
        after_help = "Example:\n  vdyn run scenarios/speed_bump_unloaded.toml scenarios/speed_bump_loaded.toml\n  \
        vdyn plot compare out/speed_bump_unloaded out/speed_bump_loaded -o out/compare"
    )]
    Compare(PlotCompareArgs),
    /// Amplitude of every DOF against the first axis of a sweep (a factor or a --set key); with
    /// two axes also a heat map per DOF over both (sweep_heatmap).
    #[command(
        after_help = "Examples:\n  vdyn sweep --stiffness 0.7..1.3 -o out/sweep\n  vdyn plot sweep out/sweep\n  \
        vdyn sweep scenarios/hole_loaded.toml --set run.speed_kmh=10..80:5 -o out/speed\n  vdyn plot sweep out/speed"
    )]
    Sweep(PlotSweepArgs),
    /// The spring and damper curves with their linear fits and scaled copies.
    #[command(
        after_help = "Example:\n  vdyn plot curves scenarios/hole_loaded.toml --factors 0.7,1.3"
    )]
    Curves(PlotCurvesArgs),
    /// Comfort vs road holding over the cases of a sweep, with the Pareto front.
    #[command(
        after_help = "Examples:\n  vdyn sweep scenarios/hole_loaded_realistic.toml --stiffness 0.8,1,1.2 --damping 0.8,1.2 -o out/sweep\n  \
        vdyn plot tradeoff out/sweep\n  \
        vdyn plot tradeoff out/sweep --x travel.3.max_extension_m --y wheels.3.dynamic_load_coefficient"
    )]
    Tradeoff(PlotTradeoffArgs),
}

#[derive(Debug, Args)]
pub struct PlotCompareArgs {
    /// Run directories (each with a history.csv).
    #[arg(required = true, num_args = 2.., value_name = "RUN_DIR")]
    pub runs: Vec<PathBuf>,
    /// Output directory.
    #[arg(short, long, value_name = "DIR", default_value = "out/compare")]
    pub output: PathBuf,
}

#[derive(Debug, Args)]
pub struct PlotSweepArgs {
    /// Sweep directory (with sweep.json).
    #[arg(value_name = "DIR")]
    pub dir: PathBuf,
    /// Output directory (default: the sweep directory).
    #[arg(short, long, value_name = "DIR")]
    pub output: Option<PathBuf>,
    /// A sweep.csv column to draw against the first axis in sweep_metrics, one panel each;
    /// `*` stands for the wheel or corner index (wheels.*.dynamic_load_coefficient: one line
    /// per wheel); repeatable. Default: each seat's comfort.<point>.av, the largest dynamic
    /// load coefficient and the largest suspension travel, those the sweep has.
    #[arg(long = "metric", value_name = "NAME", action = ArgAction::Append)]
    pub metrics: Vec<String>,
}

#[derive(Debug, Args)]
pub struct PlotTradeoffArgs {
    /// Sweep directory (with sweep.csv and sweep.json).
    #[arg(value_name = "SWEEPDIR")]
    pub dir: PathBuf,
    /// The sweep.csv column along x (default: the first `comfort.<point>.av`).
    #[arg(long, value_name = "COLUMN")]
    pub x: Option<String>,
    /// The sweep.csv column along y (default: the largest of
    /// `wheels.1..4.dynamic_load_coefficient` of each case).
    #[arg(long, value_name = "COLUMN")]
    pub y: Option<String>,
    /// Output directory; writes DIR/tradeoff.png and .svg (default: the sweep directory).
    #[arg(short, long, value_name = "DIR")]
    pub output: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub struct PlotCurvesArgs {
    /// Scenario TOML file.
    #[arg(value_name = "SCENARIO")]
    pub scenario: PathBuf,
    /// Also draw the curves scaled by these factors (comma list).
    #[arg(long, value_name = "LIST", default_value = "0.7,1.3")]
    pub factors: String,
    /// Output directory; writes DIR/<name>/springs.* and dampers.*.
    #[arg(short, long, value_name = "DIR", default_value = "out")]
    pub output: PathBuf,
}

/// `--set KEY=VALUE`: numeric keys of the scenario set on the command line, one value each (the
/// single-run form of `vdyn sweep --set`).
#[derive(Debug, Clone, Default, Args)]
pub struct SetArgs {
    /// Set a numeric key of the scenario, by its dotted TOML path: KEY=VALUE (e.g.
    /// run.speed_kmh=60, vehicle.sprung_mass=9000); repeatable. The scenario is validated as a
    /// file with the values written in (`vdyn sweep --set` takes ranges of them).
    #[arg(long = "set", value_name = "KEY=VALUE", action = ArgAction::Append, allow_hyphen_values = true)]
    pub set: Vec<String>,
}

#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scenario TOML files.
    #[arg(required = true, value_name = "SCENARIO")]
    pub scenarios: Vec<PathBuf>,
    /// Output directory; each scenario writes to DIR/<name>/.
    #[arg(short, long, value_name = "DIR", default_value = "out")]
    pub output: PathBuf,
    /// Print nothing but errors: no table and no warnings (they stay in summary.json).
    #[arg(short, long)]
    pub quiet: bool,
    /// Write the outputs as usual, then exit 1 if there were warnings, with one line saying how
    /// many of which kinds (for CI).
    #[arg(long)]
    pub deny_warnings: bool,
    /// Also draw figures (PNG and SVG) next to the history.
    #[arg(long)]
    pub plot: bool,
    /// History file format, overriding the scenarios' `run.history_format`: csv
    /// (history.csv) or npy (history.npy, a NumPy structured array; much faster to write).
    #[arg(long, value_name = "FORMAT", value_parser = clap::value_parser!(HistoryFormat))]
    pub history_format: Option<HistoryFormat>,
    /// Integration method, overriding the scenarios' `run.integrator`: rk4 (fixed run.step)
    /// or dopri5 (adaptive, error-controlled by run.rtol and run.atol).
    #[arg(long, value_name = "METHOD", value_parser = clap::value_parser!(Method))]
    pub integrator: Option<Method>,
    #[command(flatten)]
    pub set: SetArgs,
}

#[derive(Debug, Args)]
pub struct CheckArgs {
    /// Scenario TOML file.
    #[arg(value_name = "SCENARIO")]
    pub scenario: PathBuf,
    /// Print nothing but errors: no description and no warnings.
    #[arg(short, long)]
    pub quiet: bool,
    #[command(flatten)]
    pub set: SetArgs,
}

#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Base scenario; default: the paper's sweep case (loaded truck, nonlinear curves,
    /// 1 m x 0.15 m hole under the right wheels at 40 km/h).
    #[arg(value_name = "SCENARIO")]
    pub scenario: Option<PathBuf>,
    /// Sweep a numeric key of the scenario, by its dotted TOML path: KEY=RANGE (e.g.
    /// run.speed_kmh=10..80:5, vehicle.front.bump_stop.at=-0.3,-0.25); repeatable. Each case is
    /// the scenario with the keys set, validated as a file; the columns are named by the keys.
    #[arg(long = "set", value_name = "KEY=RANGE", action = ArgAction::Append, allow_hyphen_values = true)]
    pub set: Vec<String>,
    // One range per sweep axis: --stiffness, --damping, ...
    #[command(flatten)]
    pub axes: AxisRanges,
    /// Grid step of START..END ranges (END must lie on the grid).
    #[arg(long, default_value_t = 0.1)]
    pub step: f64,
    /// Worker threads (default: all cores).
    #[arg(short, long, value_name = "N")]
    pub jobs: Option<usize>,
    /// Run only the cases with index mod N == K and write a shard for `vdyn merge`.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Also write each case's history (in the scenario's run.history_format) under
    /// DIR/cases/<case>/.
    #[arg(long)]
    pub keep_histories: bool,
    /// Format of the kept histories, overriding the scenario's run.history_format: csv or npy.
    #[arg(long, value_name = "FORMAT", requires = "keep_histories", value_parser = clap::value_parser!(HistoryFormat))]
    pub history_format: Option<HistoryFormat>,
    /// Integration method of every case, overriding the scenario's `run.integrator`: rk4 or
    /// dopri5.
    #[arg(long, value_name = "METHOD", value_parser = clap::value_parser!(Method))]
    pub integrator: Option<Method>,
    /// How each case is evaluated: time (a run, as `vdyn run`) or spectral (the spectral
    /// method on the scenario's ISO 8608 road, as `vdyn spectral`: r.m.s. responses without a
    /// run; sweep.csv has spectral.json's numbers as columns).
    #[arg(long, value_name = "METHOD", default_value_t = SweepMethod::Time, value_parser = clap::value_parser!(SweepMethod))]
    pub method: SweepMethod,
    /// With --method spectral: log-spaced spatial frequencies over the road's band, as
    /// `vdyn spectral --points` [default: 2000].
    #[arg(long, value_name = "N")]
    pub points: Option<usize>,
    /// Output directory.
    #[arg(short, long, value_name = "DIR", default_value = "out/sweep")]
    pub output: PathBuf,
    /// No progress bar, no table and no warning lines (the warnings stay in sweep.csv and
    /// sweep.json).
    #[arg(short, long)]
    pub quiet: bool,
    /// Write the outputs as usual, then exit 1 if there were warnings, with one line saying how
    /// many of which kinds (for CI).
    #[arg(long)]
    pub deny_warnings: bool,
    /// Also draw amplitude vs the first axis (whole sweeps with 1 or 2 axes; with 2, heat maps
    /// too) and the sweep's metrics (sweep_metrics; see `vdyn plot sweep --metric`).
    #[arg(long)]
    pub plot: bool,
    /// With --plot: a sweep.csv column for sweep_metrics (as `vdyn plot sweep --metric`);
    /// repeatable.
    #[arg(long = "metric", value_name = "NAME", action = ArgAction::Append, requires = "plot")]
    pub metrics: Vec<String>,
    /// Finish an interrupted sweep: with the same arguments, run only the cases missing from
    /// the sweep (or shard) file in DIR; the files end as an uninterrupted run's. Without such a
    /// file, every case runs.
    #[arg(long)]
    pub resume: bool,
}

/// The range given for each sweep axis, in [`AxisKind::ALL`] order: one flag per kind, named after
/// it (`front_stiffness` is `--front-stiffness RANGE`).
#[derive(Debug, Clone, Default)]
pub struct AxisRanges(pub Vec<(AxisKind, String)>);

/// The long flag of an axis kind without its dashes: its name in kebab case (`front-stiffness`).
fn long_name(kind: AxisKind) -> String {
    kind.name().replace('_', "-")
}

/// The flag of an axis kind, for messages (`--front-stiffness`).
pub fn axis_flag(kind: AxisKind) -> String {
    format!("--{}", long_name(kind))
}

impl Args for AxisRanges {
    fn augment_args(cmd: clap::Command) -> clap::Command {
        // clap keeps flag names as `&'static str`: they are made once per process.
        static LONG_NAMES: LazyLock<[String; AxisKind::ALL.len()]> =
            LazyLock::new(|| AxisKind::ALL.map(long_name));
        let flags = AxisKind::ALL.into_iter().zip(LONG_NAMES.iter());
        flags.fold(cmd, |cmd, (kind, long)| {
            // The first flag of the list explains the range syntax for all of them.
            let help = if kind == AxisKind::ALL[0] {
                format!(
                    "{}: START..END (grid of --step), START..END:STEP, or a comma list",
                    kind.description()
                )
            } else {
                kind.description().to_string()
            };
            cmd.arg(
                Arg::new(kind.name())
                    .long(long.as_str())
                    .value_name("RANGE")
                    .allow_hyphen_values(true)
                    .action(ArgAction::Set)
                    .help(help),
            )
        })
    }

    fn augment_args_for_update(cmd: clap::Command) -> clap::Command {
        Self::augment_args(cmd)
    }
}

impl FromArgMatches for AxisRanges {
    fn from_arg_matches(matches: &ArgMatches) -> Result<Self, clap::Error> {
        Self::from_arg_matches_mut(&mut matches.clone())
    }

    fn from_arg_matches_mut(matches: &mut ArgMatches) -> Result<Self, clap::Error> {
        let mut ranges = Vec::new();
        for kind in AxisKind::ALL {
            let range = matches
                .try_remove_one::<String>(kind.name())
                .map_err(|e| clap::Error::raw(clap::error::ErrorKind::InvalidValue, e))?;
            if let Some(range) = range {
                ranges.push((kind, range));
            }
        }
        Ok(AxisRanges(ranges))
    }

    fn update_from_arg_matches(&mut self, matches: &ArgMatches) -> Result<(), clap::Error> {
        *self = Self::from_arg_matches(matches)?;
        Ok(())
    }
}

#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Shard files `shard-K-of-N.json` (written by `vdyn sweep --shard K/N`; not sweep.json),
    /// or directories holding them.
    #[arg(required = true, value_name = "SHARD")]
    pub shards: Vec<PathBuf>,
    /// Output directory.
    #[arg(short, long, value_name = "DIR", default_value = "out/sweep")]
    pub output: PathBuf,
    /// Print nothing but errors: no summary line and no warning lines.
    #[arg(short, long)]
    pub quiet: bool,
    /// Write the outputs as usual, then exit 1 if there were warnings, with one line saying how
    /// many of which kinds (for CI).
    #[arg(long)]
    pub deny_warnings: bool,
}

#[derive(Debug, Args)]
pub struct ModesArgs {
    /// Scenario TOML file (its vehicle and suspension; the road is ignored).
    #[arg(value_name = "SCENARIO")]
    pub scenario: PathBuf,
    /// Also write the modes as JSON to this file.
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
    #[command(flatten)]
    pub set: SetArgs,
}

#[derive(Debug, Args)]
pub struct FrfArgs {
    /// Scenario TOML file (vehicle, suspension, speed and `[comfort] point`).
    #[arg(value_name = "SCENARIO")]
    pub scenario: PathBuf,
    /// Lowest frequency, Hz.
    #[arg(long, default_value_t = 0.1)]
    pub fmin: f64,
    /// Highest frequency, Hz.
    #[arg(long, default_value_t = 50.0)]
    pub fmax: f64,
    /// Number of log-spaced frequencies.
    #[arg(long, default_value_t = 400)]
    pub points: usize,
    /// `road` (both tracks in phase, rear delayed by wheelbase / speed) or wheel1 .. wheel4.
    #[arg(long, default_value = "road")]
    pub input: String,
    /// With `--input road`: no wheelbase delay (all four wheels in phase).
    #[arg(long)]
    pub no_delay: bool,
    /// Also draw the Bode figures next to frf.csv: bode (the DOFs), bode_accel_point,
    /// bode_tyre_forces and bode_suspension_deflections (PNG and SVG).
    #[arg(long)]
    pub plot: bool,
    /// Output directory; writes DIR/<name>/frf.csv.
    #[arg(short, long, value_name = "DIR", default_value = "out")]
    pub output: PathBuf,
    #[command(flatten)]
    pub set: SetArgs,
}

#[derive(Debug, Args)]
pub struct ComfortArgs {
    /// CSV file with a header line, a time column (s, uniform steps; `t` unless --time-column
    /// names another) and the acceleration column.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// The acceleration column: m/s^2, or rad/s^2 for roll and pitch.
    #[arg(long, value_name = "NAME")]
    pub column: String,
    /// The time column, s.
    #[arg(long, value_name = "NAME", default_value = vdyn::comfort::TIME_COLUMN)]
    pub time_column: String,
    /// Axis, which picks the weighting: z (Wk), x or y (Wd), roll or pitch (We). Without it,
    /// the axis a column name ending in _x, _y, _z, _roll or _pitch says (a note tells which);
    /// any other column needs it.
    #[arg(long, value_parser = clap::value_parser!(Axis))]
    pub axis: Option<Axis>,
    /// Resample (linear interpolation) to this rate before filtering, Hz (at least 1000);
    /// default: the file's own rate, raised to 1000 Hz when it is lower.
    #[arg(long, value_name = "HZ")]
    pub rate: Option<f64>,
    /// Also write aw, vdv, mtvv, crest, peak and duration_s as JSON to this file.
    #[arg(long, value_name = "OUT")]
    pub json: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub struct RoadArgs {
    /// Scenario TOML file.
    #[arg(value_name = "SCENARIO")]
    pub scenario: PathBuf,
    /// Output directory; writes DIR/<name>/road.csv and road.json.
    #[arg(short, long, value_name = "DIR", default_value = "out")]
    pub output: PathBuf,
    /// Also draw the profile and its PSD (PNG and SVG).
    #[arg(long)]
    pub plot: bool,
}

#[derive(Debug, Args)]
pub struct SpectralArgs {
    /// Scenario TOML file with a `kind = "iso8608"` road.
    #[arg(value_name = "SCENARIO")]
    pub scenario: PathBuf,
    /// Number of log-spaced spatial frequencies over the road's band [n_min, n_max].
    #[arg(long, default_value_t = vdyn::analysis::spectral::DEFAULT_POINTS)]
    pub points: usize,
    /// Output directory; writes DIR/<name>/spectral.json and spectral_psd.csv.
    #[arg(short, long, value_name = "DIR", default_value = "out")]
    pub output: PathBuf,
    /// Also draw the response PSDs (PNG and SVG).
    #[arg(long)]
    pub plot: bool,
    #[command(flatten)]
    pub set: SetArgs,
}

#[derive(Debug, Args)]
pub struct PsdArgs {
    /// A history (history.csv, history.npy) or a CSV file with a header line and a time column
    /// (s, uniform steps; any rate).
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// A column to estimate; repeatable (one PSD each, in the order given).
    #[arg(long = "column", value_name = "NAME", required = true, action = ArgAction::Append)]
    pub columns: Vec<String>,
    /// The time column, s.
    #[arg(long, value_name = "NAME", default_value = vdyn::comfort::TIME_COLUMN)]
    pub time_column: String,
    /// Welch segment length, s (rounded to whole samples; the frequency resolution is
    /// 1 / SECONDS); the file must hold at least one segment.
    #[arg(long, value_name = "SECONDS", default_value_t = vdyn::spectrum::DEFAULT_SEGMENT_S)]
    pub segment: f64,
    /// The speed the history was run at, km/h: gives the road columns z1..z4 a spatial PSD in
    /// m^2/(cycles/m) (for the ISO 8608 classes). A history's summary.json does not record it.
    #[arg(long, value_name = "KMH")]
    pub speed_kmh: Option<f64>,
    /// Output CSV (default: psd.csv beside FILE); psd.json is written beside it with the same
    /// stem, and the figure with --plot.
    #[arg(short, long, value_name = "OUT")]
    pub output: Option<PathBuf>,
    /// Also draw the PSDs on log-log axes (PNG and SVG, the stem of the output).
    #[arg(long)]
    pub plot: bool,
}
