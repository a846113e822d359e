//! `stragen check | srdf`, and the collision options `stragen plan --collisions` shares.

use crate::common::{Files, load_layout};
use anyhow::{Context, Result, bail};
use robot_collision::{AcmOptions, AllowedCollisions, MissingMeshes, PackagePaths, RobotGeometry};
use std::io::Write as _;
use std::path::{Path, PathBuf};
use stragen_groups::Layout;
use stragen_robot::collision::{CollisionCheck, CollisionOptions, DEFAULT_MARGIN};

/// Where the robot's collision geometry, allowed pairs and obstacles come from.
#[derive(clap::Args, Debug)]
pub(crate) struct CollisionArgs {
    /// Obstacles: a scene file (JSON: boxes, spheres, cylinders, capsules, meshes with
    /// poses in the robot's root frame; see the README).
    #[arg(long)]
    scene: Option<PathBuf>,
    /// An SRDF whose `<disable_collisions>` pairs are not checked (the robot's MoveIt
    /// package's, or `stragen srdf`'s); without one the allowed-collision matrix is
    /// computed as MoveIt's setup assistant does (10 000 seeded samples).
    #[arg(long)]
    srdf: Option<PathBuf>,
    /// A folder searched for `package://pkg/…` meshes, as DIR/pkg/… (or DIR/… when DIR
    /// is the package itself); repeatable, searched before ROS_PACKAGE_PATH.
    #[arg(long = "package-path", value_name = "DIR")]
    package_path: Vec<PathBuf>,
    /// The segment margin (m): no point of a link lies deeper than this inside another
    /// body anywhere on a segment called collision-free.
    #[arg(long, default_value_t = DEFAULT_MARGIN)]
    collision_margin: f64,
    /// Leave out collision meshes that are missing or unreadable (a warning each)
    /// instead of refusing the robot.
    #[arg(long)]
    skip_missing_meshes: bool,
}

impl CollisionArgs {
    /// Whether any option is given (they need --collisions on `plan`).
    pub(crate) fn given(&self) -> Option<&'static str> {
        if self.scene.is_some() {
            Some("--scene")
        } else if self.srdf.is_some() {
            Some("--srdf")
        } else if !self.package_path.is_empty() {
            Some("--package-path")
        } else if self.collision_margin != DEFAULT_MARGIN {
            Some("--collision-margin")
        } else if self.skip_missing_meshes {
            Some("--skip-missing-meshes")
        } else {
            None
        }
    }

    /// The files read, for the overwrite check.
    pub(crate) fn files(&self, files: Files) -> Files {
        files
            .input("--scene", self.scene.as_deref())
            .input("--srdf", self.srdf.as_deref())
            .inputs("--package-path", &self.package_path)
    }

    /// The segment margin, m.
    pub(crate) fn margin(&self) -> f64 {
        self.collision_margin
    }

    fn packages(&self) -> PackagePaths {
        PackagePaths::new(&self.package_path).with_ros_package_path()
    }

    fn missing(&self) -> MissingMeshes {
        if self.skip_missing_meshes {
            MissingMeshes::Skip
        } else {
            MissingMeshes::Error
        }
    }

    /// The collision model of `model` (read from `urdf`), as these options say, what it
    /// checks said on standard error.
    pub(crate) fn checker(
        &self,
        model: &urdf_model::Model,
        urdf: &Path,
    ) -> Result<robot_collision::CollisionModel> {
        let geometry = RobotGeometry::from_urdf(model, urdf, &self.packages(), self.missing())?;
        for s in geometry.skipped() {
            errln!("warning: skipped: {s}");
        }
        let (allowed, matrix) = match &self.srdf {
            Some(srdf) => (
                AllowedCollisions::read_srdf(srdf, model)?,
                srdf.display().to_string(),
            ),
            None => (
                AllowedCollisions::compute(model, &geometry, &AcmOptions::default())?,
                "computed (10000 samples, seed 0)".to_owned(),
            ),
        };
        let scene = match &self.scene {
            Some(s) => robot_collision::Scene::read(s)?,
            None => robot_collision::Scene::empty(),
        };
        let checker = robot_collision::CollisionModel::new(model, geometry, allowed, &scene)?;
        errln!(
            "collisions: {} pairs checked ({} allowed: {matrix}), {} obstacle(s)",
            checker.pair_count(),
            checker.allowed().len(),
            scene.len()
        );
        Ok(checker)
    }

    /// The collision check of the robot `layout` records (or `urdf`), its warnings and
    /// what it checks said on standard error.
    pub(crate) fn check(&self, layout: &Layout, urdf: Option<&Path>) -> Result<CollisionCheck> {
        let options = CollisionOptions {
            packages: self.packages(),
            missing: self.missing(),
            srdf: self.srdf.clone(),
            scene: self.scene.clone(),
            margin: self.collision_margin,
            ..CollisionOptions::default()
        };
        let check = CollisionCheck::for_layout(layout, urdf, &options)?;
        let checker = check.checker();
        let obstacles = checker.bodies().len() - checker.model().links().len();
        errln!(
            "collisions: {} pairs checked ({} allowed: {}), {} obstacle(s), segment margin {} mm",
            checker.pair_count(),
            checker.allowed().len(),
            check.matrix(),
            obstacles,
            check.margin() * 1e3
        );
        Ok(check)
    }
}

/// Options of `stragen check`.
#[derive(clap::Args, Debug)]
pub(crate) struct CheckArgs {
    /// A trajectory (JSON or CSV written by `stragen plan`) or a data set (CSV): every
    /// row, and every segment between consecutive rows.
    file: PathBuf,
    /// The map whose layout the file's columns are (a trajectory's map).
    #[arg(long, conflicts_with = "layout")]
    map: Option<PathBuf>,
    /// The layout JSON of a data set (written beside it by `stragen generate`).
    #[arg(long)]
    layout: Option<PathBuf>,
    /// The robot's URDF, when it is not where the layout records it, or for a layout
    /// that records none.
    #[arg(long)]
    urdf: Option<PathBuf>,
    /// Check the rows only, not the segments between them (for data sets whose rows
    /// are not a motion).
    #[arg(long)]
    rows_only: bool,
    /// Write every collision found (row or segment, pairs, depths) as JSON.
    #[arg(long)]
    json: Option<PathBuf>,
    #[command(flatten)]
    collisions: CollisionArgs,
}

/// The rows of a trajectory JSON or a CSV (a trajectory's leading `step,node,time_s,row`
/// columns dropped).
fn read_rows(path: &Path, layout: &Layout) -> Result<Vec<Vec<f64>>> {
    if path.extension().is_some_and(|e| e == "json") {
        let t = stragen_plan::Trajectory::read_json(path)?;
        if t.rows().first().is_some_and(|r| r.len() != layout.dim()) {
            bail!(
                "{}: its rows have {} values, the layout {} columns",
                path.display(),
                t.rows()[0].len(),
                layout.dim()
            );
        }
        return Ok(t.rows().to_vec());
    }
    let text = stragen_groups::fsio::read_to_string_bounded(
        path,
        stragen_plan::MAX_TRAJECTORY_QUERY_BYTES,
    )?;
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(text.as_bytes());
    let mut out = csv::Writer::from_writer(Vec::new());
    let mut keep: Option<Vec<bool>> = None;
    for record in reader.records() {
        let record = record.with_context(|| format!("{}: malformed CSV", path.display()))?;
        let keep = keep.get_or_insert_with(|| {
            record
                .iter()
                .map(|n| {
                    let n = n.trim();
                    !(stragen_plan::TRAJECTORY_COLUMNS.contains(&n)
                        && layout.column_index(n).is_none())
                })
                .collect()
        });
        out.write_record(
            record
                .iter()
                .zip(keep.iter())
                .filter(|(_, k)| **k)
                .map(|(v, _)| v),
        )?;
    }
    let bytes = out.into_inner().context("buffering the CSV")?;
    let table = stragen_groups::table::read_csv_from(bytes.as_slice(), path, layout, 1)?;
    Ok((0..table.len()).map(|i| table.row(i).to_vec()).collect())
}

impl CheckArgs {
    pub(crate) fn files(&self) -> Files {
        self.collisions
            .files(Files::default())
            .input("FILE", self.file.as_path())
            .input("--map", self.map.as_deref())
            .input("--layout", self.layout.as_deref())
            .input("--urdf", self.urdf.as_deref())
            .output("--json", self.json.as_deref())
    }
}

pub(crate) fn check(args: CheckArgs, quiet: bool) -> Result<()> {
    let layout = match (&args.map, &args.layout) {
        (Some(map), _) => stragen_map::Map::load(map)?.layout().clone(),
        (None, Some(layout)) => load_layout(layout)?,
        (None, None) => {
            bail!("give the file's layout: --map (a trajectory's) or --layout (a data set's)")
        }
    };
    args.files().refuse_recorded_urdf(&layout)?;
    let check = args.collisions.check(&layout, args.urdf.as_deref())?;
    let rows = read_rows(&args.file, &layout)?;
    let mut report = Vec::new();
    let mut rows_hit = 0;
    let mut deepest: Option<(f64, String)> = None;
    for (k, row) in rows.iter().enumerate() {
        let contacts = check.contacts(row)?;
        if contacts.is_empty() {
            continue;
        }
        rows_hit += 1;
        let c = &contacts[0];
        if deepest.as_ref().is_none_or(|d| c.depth > d.0) {
            deepest = Some((c.depth, format!("{c}, row {k}")));
        }
        report.push(serde_json::json!({"row": k, "contacts": contacts}));
    }
    let mut segments_hit = 0;
    let segments = if args.rows_only {
        0
    } else {
        rows.len().saturating_sub(1)
    };
    for k in 0..segments {
        let s = check.segment(&rows[k], &rows[k + 1])?;
        if let Some((t, contacts)) = s.blocked {
            segments_hit += 1;
            report.push(serde_json::json!({"segment": [k, k + 1], "at": t, "contacts": contacts}));
        }
    }
    if let Some(json) = &args.json {
        let doc = serde_json::json!({
            "file": args.file,
            "rows": rows.len(),
            "rows_in_collision": rows_hit,
            "segments": segments,
            "segments_in_collision": segments_hit,
            "margin_m": check.margin(),
            "collisions": report,
        });
        stragen_groups::fsio::write_atomic(json, |w| {
            w.write_all(serde_json::to_string_pretty(&doc)?.as_bytes())
        })?;
    }
    outln!(
        "{}: {rows_hit} of {} rows in collision{}{}",
        args.file.display(),
        rows.len(),
        if args.rows_only {
            String::new()
        } else {
            format!(", {segments_hit} of {segments} segments")
        },
        deepest.map_or(String::new(), |(_, d)| format!("; deepest: {d}")),
    )?;
    if let Some(json) = &args.json {
        crate::common::wrote(
            quiet,
            json,
            format_args!("collision report of {} rows", rows.len()),
        )?;
    }
    if rows_hit + segments_hit > 0 {
        bail!("{} collide", if rows_hit > 0 { "rows" } else { "segments" });
    }
    Ok(())
}

/// Options of `stragen srdf`.
#[derive(clap::Args, Debug)]
pub(crate) struct SrdfArgs {
    /// The robot's URDF.
    #[arg(long)]
    urdf: PathBuf,
    /// A folder searched for `package://` meshes (repeatable; then ROS_PACKAGE_PATH).
    #[arg(long = "package-path", value_name = "DIR")]
    package_path: Vec<PathBuf>,
    /// Configurations sampled (MoveIt's default sampling density).
    #[arg(long, default_value_t = 10_000)]
    samples: usize,
    /// The sampler's seed.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Leave out collision meshes that are missing or unreadable (a warning each).
    #[arg(long)]
    skip_missing_meshes: bool,
    /// The SRDF to write.
    #[arg(long, short = 'o')]
    out: PathBuf,
}

impl SrdfArgs {
    pub(crate) fn files(&self) -> Files {
        Files::default()
            .input("--urdf", self.urdf.as_path())
            .inputs("--package-path", &self.package_path)
            .output("-o", self.out.as_path())
    }
}

pub(crate) fn srdf(args: SrdfArgs, quiet: bool) -> Result<()> {
    let model = urdf_model::Model::from_urdf_file(&args.urdf)?;
    let packages = PackagePaths::new(&args.package_path).with_ros_package_path();
    let missing = if args.skip_missing_meshes {
        MissingMeshes::Skip
    } else {
        MissingMeshes::Error
    };
    let geometry = RobotGeometry::from_urdf(&model, &args.urdf, &packages, missing)?;
    for s in geometry.skipped() {
        errln!("warning: skipped: {s}");
    }
    let options = AcmOptions {
        samples: args.samples,
        seed: args.seed,
        ..AcmOptions::default()
    };
    let acm = AllowedCollisions::compute(&model, &geometry, &options)?;
    stragen_groups::fsio::write_atomic(&args.out, |w| w.write_all(acm.to_srdf().as_bytes()))?;
    let counts: Vec<String> = acm
        .counts()
        .iter()
        .map(|(r, n)| format!("{n} {}", r.name()))
        .collect();
    outln!(
        "{}: {} pairs of {} links' collision shapes not checked ({}); {} samples, seed {}",
        model.name(),
        acm.len(),
        geometry
            .links()
            .iter()
            .filter(|b| !b.shapes.is_empty())
            .count(),
        counts.join(", "),
        args.samples,
        args.seed,
    )?;
    crate::common::wrote(
        quiet,
        &args.out,
        format_args!("SRDF of {} disabled collision pairs", acm.len()),
    )?;
    Ok(())
}
