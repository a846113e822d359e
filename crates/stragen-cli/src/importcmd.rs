//! `stragen import`: a ROS 2 recording's joint states as a data set (CSV + layout JSON).

use anyhow::{Context, Result};
use kanguera_data::layout_path_for;
use std::path::PathBuf;

/// Options of `stragen import`.
#[derive(clap::Args, Debug)]
#[command(allow_negative_numbers = true)]
pub(crate) struct ImportArgs {
    /// The recording: a rosbag2 folder, or its `.mcap` or `.db3` file (MCAP or SQLite3
    /// storage, CDR-encoded messages), or a ROS 1 `.bag` (told by the first bytes).
    #[arg(long, value_name = "FILE")]
    bag: PathBuf,
    /// The topic of `sensor_msgs/msg/JointState` messages.
    #[arg(long, default_value = "/joint_states")]
    topic: String,
    /// The robot's URDF: its tips' positions and static torques computed by the model at
    /// every row, as `generate --urdf` computes them, and the robot recorded in the
    /// layout (so `plan`, `view`… know it).
    #[arg(long, value_name = "FILE")]
    urdf: Option<PathBuf>,
    /// A link whose origin makes three position columns (with --urdf; repeat).
    #[arg(long = "tip", value_name = "LINK")]
    tips: Vec<String>,
    /// Gravity gx,gy,gz in the URDF's root frame, m/s² (with --urdf).
    #[arg(long, value_parser = crate::generate::parse_triple, default_value = "0,0,-9.80665", allow_hyphen_values = true)]
    gravity: [f64; 3],
    /// Only these joints are columns (comma-separated; with --urdf, the ones that vary,
    /// the robot's others held) [default: every recorded joint].
    #[arg(
        long,
        value_name = "JOINT,…",
        value_delimiter = ',',
        conflicts_with = "chain"
    )]
    joints: Vec<String>,
    /// With --urdf: only the actuated joints between two links vary, the rest held.
    #[arg(long, value_name = "ROOT_LINK:TIP_LINK", value_parser = crate::generate::parse_chain, requires = "urdf")]
    chain: Option<(String, String)>,
    /// With --urdf: holds a joint the recording lacks at a value, rad or m (repeat).
    #[arg(long, value_name = "JOINT=VALUE", value_parser = crate::generate::parse_hold, allow_hyphen_values = true, requires = "urdf")]
    hold: Vec<(String, f64)>,
    /// Rows at this rate, Hz (each column linear between the messages around the row's
    /// time) [default: one row per message].
    #[arg(long, value_name = "HZ")]
    rate: Option<f64>,
    /// CSV file to write.
    #[arg(long, short = 'o')]
    out: PathBuf,
    /// Layout JSON to write [default: the CSV's name with `.layout.json`].
    #[arg(long)]
    layout: Option<PathBuf>,
}

impl ImportArgs {
    fn layout_path(&self) -> PathBuf {
        self.layout
            .clone()
            .unwrap_or_else(|| layout_path_for(&self.out))
    }

    pub(crate) fn files(&self) -> crate::common::Files {
        crate::common::Files::default()
            .input("--bag", Some(self.bag.as_path()))
            .input("--urdf", self.urdf.as_deref())
            .output("-o", self.out.as_path())
            .output("--layout", self.layout_path().as_path())
    }
}

pub(crate) fn import(args: ImportArgs, quiet: bool) -> Result<()> {
    if args.urdf.is_none() && !args.tips.is_empty() {
        anyhow::bail!("--tip needs --urdf");
    }
    if args.urdf.is_none() && args.gravity != urdf_model::STANDARD_GRAVITY {
        anyhow::bail!("--gravity needs --urdf");
    }
    let recording = robot_logs::Recording::read(&args.bag, &args.topic)?;
    let options = robot_logs::RowOptions {
        joints: match (&args.urdf, args.joints.is_empty()) {
            (None, false) => Some(args.joints.clone()),
            _ => None,
        },
        rate: args.rate,
    };
    let mut rows = robot_logs::JointRows::new(&recording, &options)?;
    if let Some(urdf) = &args.urdf {
        let (source, model) = urdf_data::UrdfSource::read(urdf).context("--urdf")?;
        let joints =
            crate::generate::joint_selection(&args.joints, args.chain.as_ref(), &args.hold);
        let robot = urdf_data::RowModel::with_joints(&model, &args.tips, args.gravity, &joints)?
            .with_source(&source);
        rows = rows.with_robot(robot)?;
    }
    for note in rows.notes() {
        errln!("note: {note}");
    }
    let layout = args.layout_path();
    rows.write_csv(&args.out, &layout)?;
    let n = rows.times_ns().len();
    let span = match rows.times_ns() {
        [first, .., last] => format!(" over {:.3} s", (last - first) as f64 * 1e-9),
        _ => String::new(),
    };
    crate::common::wrote(
        quiet,
        &args.out,
        format_args!(
            "{n} rows from {} messages of {}{span}, {} columns ({} joints{})",
            recording.messages.len(),
            args.topic,
            rows.layout().dim(),
            rows.joints().len(),
            if rows.has_efforts() {
                ", measured efforts"
            } else {
                ""
            }
        ),
    )?;
    crate::common::wrote(
        quiet,
        &layout,
        format_args!(
            "its layout, {} groups{}",
            rows.layout().groups().len(),
            if args.urdf.is_some() {
                " (recording the robot's URDF: path, SHA-256, tips, gravity, held joints)"
            } else {
                ""
            }
        ),
    )?;
    Ok(())
}
