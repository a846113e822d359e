//! `stragen generate`: a Kanguera hand data set, or one of any robot from its URDF.

use crate::progress::{bar, mib, peak_rss_bytes};
use anyhow::Result;
use clap::ValueEnum;
use kanguera_data::{DatasetParams, Mode, check_variation, layout_path_for, parse_order};
use kanguera_model::Hand;
use std::path::{Path, PathBuf};
use std::time::Instant;
use urdf_data::{DatasetParams as UrdfParams, Mode as UrdfMode};

#[derive(Clone, Copy, Debug, ValueEnum)]
pub(crate) enum ModeName {
    /// Digits open one after another (the paper's simulation 1).
    Sequential,
    /// Digits open together with seeded per-digit variation (simulation 2).
    Parallel,
    /// Each digit's closure drawn independently per row.
    Independent,
    /// Every actuated angle drawn uniformly inside its limits.
    Workspace,
    /// Smooth seeded motion inside the limits, like motor babbling (with --urdf).
    Babble,
    /// One joint after another from its lower to its upper limit (with --urdf).
    Sweep,
}

/// Options of `stragen generate`.
#[derive(clap::Args, Debug)]
#[command(allow_negative_numbers = true)]
pub(crate) struct Args {
    /// How the robot moves from row to row.
    #[arg(long, value_enum, default_value = "workspace")]
    mode: ModeName,
    /// A robot's URDF instead of the Kanguera hand (modes workspace, babble, sweep;
    /// columns `<tip>.x/.y/.z`, `<joint>`, `<joint>.tau`).
    #[arg(long, value_name = "FILE")]
    urdf: Option<PathBuf>,
    /// A link whose origin makes three position columns (with --urdf; repeat for
    /// several) [default: the leaves of the tree].
    #[arg(long = "tip", value_name = "LINK")]
    tips: Vec<String>,
    /// Only these actuated joints vary (with --urdf; comma-separated names): every
    /// other joint is held (--hold, or its default) and has no columns.
    #[arg(
        long,
        value_name = "JOINT,…",
        value_delimiter = ',',
        conflicts_with = "chain"
    )]
    joints: Vec<String>,
    /// Only the actuated joints between two links vary (with --urdf): those on the way
    /// from the root to TIP_LINK below ROOT_LINK; the rest are held. The tip link is
    /// then the default --tip.
    #[arg(long, value_name = "ROOT_LINK:TIP_LINK", value_parser = parse_chain)]
    chain: Option<(String, String)>,
    /// Holds a joint at a value, rad or m (with --urdf; repeat for several). Without
    /// --joints or --chain, the joints named are the ones held. A held joint not given
    /// here is at 0 when 0 is inside its limits, else at their middle.
    #[arg(long, value_name = "JOINT=VALUE", value_parser = parse_hold, allow_hyphen_values = true)]
    hold: Vec<(String, f64)>,
    /// Gravity gx,gy,gz in the URDF's root frame, m/s² (with --urdf).
    #[arg(long, value_parser = parse_triple, default_value = "0,0,-9.80665", allow_hyphen_values = true)]
    gravity: [f64; 3],
    /// Mean rows of one full swing of a joint (babble mode).
    #[arg(long, default_value_t = UrdfMode::DEFAULT_PERIOD)]
    period: f64,
    /// Number of rows L.
    #[arg(long, short = 'n', default_value_t = 1000)]
    samples: u64,
    /// Seed of every random draw.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Order in which the digits open (sequential mode), e.g. BCDEA.
    #[arg(long, default_value = "ABCDE")]
    order: String,
    /// Spread of the per-digit closing exponents (parallel mode).
    #[arg(long, default_value_t = Mode::DEFAULT_VARIATION)]
    variation: f64,
    /// Palm orientation as roll,pitch,yaw in rad (0,0,0 = palm down).
    #[arg(long, value_parser = parse_triple, default_value = "0,0,0", allow_hyphen_values = true)]
    palm: [f64; 3],
    /// Grip force each fingertip exerts, N.
    #[arg(long, default_value_t = 0.0)]
    grip: f64,
    /// CSV file to write.
    #[arg(long, short = 'o')]
    out: PathBuf,
    /// Layout JSON to write [default: the CSV's name with `.layout.json`].
    #[arg(long)]
    layout: Option<PathBuf>,
    /// Print rows per second and peak memory when done.
    #[arg(long)]
    stats: bool,
    /// Only states the robot can be in (with --urdf): rows in which two links (or a link
    /// and a --scene obstacle) overlap are left out — a workspace draw is redrawn, a
    /// babbling walk goes on and its rows in contact are skipped, a sweep's joint stops
    /// at contact (the next joints swept from there; fewer rows).
    #[arg(long)]
    collision_free: bool,
    #[command(flatten)]
    collision: crate::collidecmd::CollisionArgs,
}

/// Parses three comma-separated numbers (`roll,pitch,yaw`, `gx,gy,gz`).
pub(crate) fn parse_triple(s: &str) -> Result<[f64; 3], String> {
    let values: Vec<f64> = s
        .split(',')
        .map(|v| v.trim().parse::<f64>().map_err(|e| format!("`{v}`: {e}")))
        .collect::<Result<_, _>>()?;
    values
        .try_into()
        .map_err(|v: Vec<f64>| format!("expected 3 comma-separated numbers, got {}", v.len()))
}

/// Parses `ROOT_LINK:TIP_LINK`.
pub(crate) fn parse_chain(s: &str) -> Result<(String, String), String> {
    match s.split_once(':') {
        Some((root, tip)) if !root.is_empty() && !tip.is_empty() && !tip.contains(':') => {
            Ok((root.to_owned(), tip.to_owned()))
        }
        _ => Err(format!(
            "`{s}`: expected ROOT_LINK:TIP_LINK, two link names joined by one `:`"
        )),
    }
}

/// Parses `JOINT=VALUE`.
pub(crate) fn parse_hold(s: &str) -> Result<(String, f64), String> {
    let Some((name, value)) = s.split_once('=').filter(|(n, _)| !n.is_empty()) else {
        return Err(format!(
            "`{s}`: expected JOINT=VALUE, e.g. torso_lift_joint=0.1"
        ));
    };
    let value: f64 = value
        .trim()
        .parse()
        .map_err(|e| format!("`{s}`: the value `{value}`: {e}"))?;
    Ok((name.to_owned(), value))
}

/// The joints that vary and those held, from --joints, --chain and --hold.
pub(crate) fn joint_selection(
    joints: &[String],
    chain: Option<&(String, String)>,
    hold: &[(String, f64)],
) -> urdf_data::Joints {
    urdf_data::Joints::from_options(
        (!joints.is_empty()).then(|| joints.to_vec()),
        chain.cloned(),
        hold.to_vec(),
    )
}

/// The options that only one of the two generators takes, given to the other.
fn misplaced(args: &Args) -> Option<&'static str> {
    let kanguera_only = [
        (args.order != "ABCDE", "--order"),
        (args.variation != Mode::DEFAULT_VARIATION, "--variation"),
        (args.palm != [0.0; 3], "--palm"),
        (args.grip != 0.0, "--grip"),
    ];
    let urdf_only = [
        (!args.tips.is_empty(), "--tip"),
        (!args.joints.is_empty(), "--joints"),
        (args.chain.is_some(), "--chain"),
        (!args.hold.is_empty(), "--hold"),
        (args.gravity != urdf_model::STANDARD_GRAVITY, "--gravity"),
        (args.period != UrdfMode::DEFAULT_PERIOD, "--period"),
    ];
    let list: &[(bool, &'static str)] = if args.urdf.is_some() {
        &kanguera_only
    } else {
        &urdf_only
    };
    list.iter().find(|(given, _)| *given).map(|(_, name)| *name)
}

/// Writes the CSV and its layout (`--layout`, or beside the CSV) with a progress bar.
fn write_with_progress<E>(
    args: &Args,
    quiet: bool,
    write: impl FnOnce(&Path, &Path, &mut dyn FnMut(u64)) -> Result<(), E>,
) -> Result<()>
where
    anyhow::Error: From<E>,
{
    let layout = args
        .layout
        .clone()
        .unwrap_or_else(|| layout_path_for(&args.out));
    let progress = bar(args.samples, "rows", quiet);
    write(&args.out, &layout, &mut |n| progress.set_position(n))?;
    progress.finish_and_clear();
    Ok(())
}

/// A data set of the robot described by `urdf`.
fn run_urdf(args: &Args, urdf: &Path, quiet: bool) -> Result<(&'static str, u64)> {
    if !(args.period.is_finite() && args.period >= 2.0) {
        anyhow::bail!(
            "--period {} is invalid: must be a finite number of rows ≥ 2",
            args.period
        );
    }
    let mode = match args.mode {
        ModeName::Workspace => UrdfMode::Workspace,
        ModeName::Babble => UrdfMode::Babble {
            period: args.period,
        },
        ModeName::Sweep => UrdfMode::Sweep,
        other => anyhow::bail!(
            "--mode {} is a Kanguera hand mode; with --urdf use workspace, babble or sweep",
            format!("{other:?}").to_lowercase()
        ),
    };
    // The data set records its robot (the URDF's absolute path and SHA-256, tips,
    // gravity) in its layout, so every map trained on it knows its robot.
    let (source, model) = urdf_data::UrdfSource::read(urdf)?;
    let data = UrdfParams::new(mode, args.samples)
        .with_seed(args.seed)
        .with_gravity(args.gravity)
        .with_tips(args.tips.iter().cloned())
        .with_joints(joint_selection(
            &args.joints,
            args.chain.as_ref(),
            &args.hold,
        ))
        .check(&model)?
        .with_source(&source);
    let held = data.row_model().held();
    if !held.is_empty() && !quiet {
        let shown: Vec<String> = held
            .iter()
            .take(6)
            .map(|(n, v)| format!("{n} = {v}"))
            .collect();
        errln!(
            "{} of {} joints vary; {} held: {}{}",
            data.row_model().varying().len(),
            model.dof(),
            held.len(),
            shown.join(", "),
            if held.len() > shown.len() {
                format!(
                    " and {} more (all in the layout's robot record)",
                    held.len() - shown.len()
                )
            } else {
                String::new()
            }
        );
    }
    if args.collision_free {
        let checker = args.collision.checker(&model, urdf)?;
        let free = urdf_data::CollisionFree::new(data, &checker)?;
        let kept = stragen_groups::table::RowSource::len(&free);
        errln!(
            "collision-free: {kept} rows kept of {} drawn, {} in collision left out",
            free.drawn(),
            free.drawn().saturating_sub(kept)
        );
        write_with_progress(args, quiet, |csv, layout, progress| {
            stragen_groups::table::RowSource::write_csv(&free, csv, layout, progress)
        })?;
        return Ok((mode.name(), kept));
    } else {
        write_with_progress(args, quiet, |csv, layout, progress| {
            data.write_csv(csv, layout, progress)
        })?;
    }
    Ok((mode.name(), args.samples))
}

impl Args {
    pub(crate) fn files(&self) -> crate::common::Files {
        let layout = self
            .layout
            .clone()
            .unwrap_or_else(|| layout_path_for(&self.out));
        self.collision
            .files(crate::common::Files::default())
            .input("--urdf", self.urdf.as_deref())
            .output("-o", self.out.as_path())
            .output("--layout", layout.as_path())
    }
}

pub(crate) fn run(args: Args, quiet: bool) -> Result<()> {
    if let Some(option) = misplaced(&args) {
        anyhow::bail!(
            "{option} applies to {} only",
            if args.urdf.is_some() {
                "the Kanguera hand (no --urdf)"
            } else {
                "a robot given by --urdf"
            }
        );
    }
    let layout = args
        .layout
        .clone()
        .unwrap_or_else(|| layout_path_for(&args.out));
    if let (false, Some(flag)) = (args.collision_free, args.collision.given()) {
        anyhow::bail!("{flag} needs --collision-free");
    }
    if args.collision_free && args.urdf.is_none() {
        anyhow::bail!(
            "--collision-free needs --urdf (the Kanguera hand's data sets are of its own model)"
        );
    }
    let started = Instant::now();
    let (mode_name, samples) = match &args.urdf {
        Some(urdf) => run_urdf(&args, urdf, quiet)?,
        None => run_kanguera(&args, quiet)?,
    };
    let columns = crate::common::load_layout(&layout)?;
    crate::common::wrote(
        quiet,
        &args.out,
        format_args!(
            "{samples} rows of {mode_name}, {} columns",
            columns.columns().len()
        ),
    )?;
    crate::common::wrote(
        quiet,
        &layout,
        format_args!(
            "its layout, {} groups{}",
            columns.groups().len(),
            if args.urdf.is_some() {
                " (recording the robot's URDF: path, SHA-256, tips, gravity, held joints)"
            } else {
                " (recording the hand: palm, grip)"
            }
        ),
    )?;
    if args.stats {
        let seconds = started.elapsed().as_secs_f64();
        outln!(
            "{samples} rows of {mode_name} to {} in {seconds:.2} s: {:.0} rows/s, peak memory {}",
            args.out.display(),
            samples as f64 / seconds,
            mib(peak_rss_bytes())
        )?;
    }
    Ok(())
}

/// A Kanguera hand data set.
fn run_kanguera(args: &Args, quiet: bool) -> Result<(&'static str, u64)> {
    // Every option is checked, also those the mode does not use.
    let order = parse_order(&args.order)?;
    check_variation(args.variation)?;
    let mode = match args.mode {
        ModeName::Sequential => Mode::Sequential { order },
        ModeName::Parallel => Mode::Parallel {
            variation: args.variation,
        },
        ModeName::Independent => Mode::Independent,
        ModeName::Workspace => Mode::Workspace,
        ModeName::Babble | ModeName::Sweep => {
            anyhow::bail!("--mode babble and sweep need a robot: give --urdf FILE")
        }
    };
    let data = DatasetParams::new(mode, args.samples)
        .with_seed(args.seed)
        .with_palm_rpy(args.palm)
        .with_grip_force(args.grip)
        .check(&Hand::kanguera())?;
    write_with_progress(args, quiet, |csv, layout, progress| {
        data.write_csv(csv, layout, progress)
    })?;
    Ok((mode.name(), args.samples))
}
