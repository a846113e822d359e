//! Stage 5: plots, each as PNG and SVG, drawn with plotters and the DejaVu Sans font
//! committed under `xtask/assets` (no system fonts needed).

use super::Options;
use anyhow::{Context, Result};
use faer::Mat;
use kanguera_data::POSITIONS;
use kanguera_model::{Cable, Cam, CamParams, Digit, Drives, Hand, Joint, JointId, Spool};
use plotters::coord::Shift;
use plotters::coord::cartesian::Cartesian2d;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use stragen_map::Map;
use stragen_plan::Trajectory;

/// A trajectory the plans stage made, with the map it was planned on.
pub(crate) struct Planned {
    /// e.g. `sim1`.
    pub(crate) label: String,
    /// The map file.
    pub(crate) map: std::path::PathBuf,
    /// Closed fist → open hand, diffusion.
    pub(crate) trajectory: Trajectory,
}

/// A joint's name, then (motor angle °, deviation %) for its cam and its pulley.
type LinearityCurves = (String, Vec<(f64, f64)>, Vec<(f64, f64)>);

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// Draws one figure to `<dir>/<name>.png` and `.svg` (temporary file, then rename).
macro_rules! render {
    ($dir:expr, $name:expr, $size:expr, $draw:expr) => {{
        let png = $dir.join(format!("{}.png", $name));
        let tmp = $dir.join(format!(".{}.tmp.png", $name));
        {
            let root = BitMapBackend::new(&tmp, $size).into_drawing_area();
            ($draw)(root).with_context(|| format!("drawing {}", png.display()))?;
        }
        std::fs::rename(&tmp, &png)?;
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, $size).into_drawing_area();
            ($draw)(root).with_context(|| format!("drawing {}.svg", $name))?;
        }
        crate::output::write_atomic(&$dir.join(format!("{}.svg", $name)), svg.as_bytes())?;
    }};
}

type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A titled 2-D chart over `x` × `y` with its mesh and axis descriptions drawn.
fn chart<'a, DB: DrawingBackend>(
    root: &'a DrawingArea<DB, Shift>,
    title: &str,
    (x, y): (std::ops::Range<f64>, std::ops::Range<f64>),
    (x_desc, y_desc): (&str, &str),
) -> Result<Chart<'a, DB>, DrawingAreaErrorKind<DB::ErrorType>> {
    let mut builder = ChartBuilder::on(root);
    if !title.is_empty() {
        builder.caption(title, ("sans-serif", 22));
    }
    let mut chart = builder
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x, y)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .draw()?;
    Ok(chart)
}

/// Draws the legend box of a chart.
fn legend<'a, DB: DrawingBackend + 'a>(chart: &mut Chart<'a, DB>) -> DrawResult<DB> {
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
}

/// A legend entry: a short line in `style`.
fn line_key<S: Into<ShapeStyle> + Clone>(
    style: S,
) -> impl Fn((i32, i32)) -> PathElement<(i32, i32)> {
    move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style.clone())
}

fn digit_color(d: usize) -> RGBAColor {
    Palette99::pick(d).to_rgba()
}

fn bounds(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let pad = ((hi - lo) * 0.05).max(1e-9);
    (lo - pad, hi + pad)
}

fn angles_chart<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    t: &Trajectory,
    title: &str,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let start = t.columns.iter().position(|c| c == "A.theta1").unwrap_or(15);
    let degrees = |v: f64| v.to_degrees();
    let (lo, hi) = bounds(
        t.rows
            .iter()
            .flat_map(|r| r[start..start + 20].iter().map(|&v| degrees(v))),
    );
    let mut chart = chart(
        &root,
        title,
        (0f64..t.path.hops.max(1) as f64, lo..hi),
        ("trajectory step", "joint angle (°)"),
    )?;
    for d in 0..5 {
        let color = digit_color(d);
        for k in 0..4 {
            let j = start + 4 * d + k;
            let series = chart.draw_series(LineSeries::new(
                t.rows
                    .iter()
                    .enumerate()
                    .map(|(i, r)| (i as f64, degrees(r[j]))),
                color.stroke_width(if k == 1 { 2 } else { 1 }),
            ))?;
            if k == 1 {
                series
                    .label(format!("{} θ1..θ4", Digit::ALL[d]))
                    .legend(line_key(color));
            }
        }
    }
    legend(&mut chart)?;
    root.present()
}

fn fingertip_chart<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    t: &Trajectory,
    title: &str,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let (top, rest) = root.split_vertically(40);
    top.titled(title, ("sans-serif", 22))?;
    let panels = rest.split_evenly((1, 3));
    let views = [(0, 1, "x", "y"), (0, 2, "x", "z"), (1, 2, "y", "z")];
    for (panel, (a, b, na, nb)) in panels.iter().zip(views) {
        let mm = |v: f64| v * 1e3;
        let (xa, xb) = bounds(
            t.rows
                .iter()
                .flat_map(|r| (0..5).map(move |d| mm(r[3 * d + a]))),
        );
        let (ya, yb) = bounds(
            t.rows
                .iter()
                .flat_map(|r| (0..5).map(move |d| mm(r[3 * d + b]))),
        );
        let mut chart = chart(
            panel,
            "",
            (xa..xb, ya..yb),
            (&format!("{na} (mm)"), &format!("{nb} (mm)")),
        )?;
        for d in 0..5 {
            let color = digit_color(d);
            chart
                .draw_series(LineSeries::new(
                    t.rows.iter().map(|r| (mm(r[3 * d + a]), mm(r[3 * d + b]))),
                    color.stroke_width(2),
                ))?
                .label(Digit::ALL[d].to_string())
                .legend(line_key(color));
        }
        if a == 0 && b == 1 {
            legend(&mut chart)?;
        }
    }
    root.present()
}

/// Nodes projected on the first two principal components of their η columns (faer SVD).
fn pca(map: &Map) -> Result<Vec<(f64, f64)>> {
    let eta = map.layout().group(map.params().given().eta).range();
    let n = map.node_count();
    let d = eta.len();
    let mean: Vec<f64> = (0..d)
        .map(|j| {
            map.node_ids()
                .map(|k| map.weight(k)[eta.start + j])
                .sum::<f64>()
                / n as f64
        })
        .collect();
    let x = Mat::<f64>::from_fn(n, d, |i, j| {
        map.weight(stragen_map::NodeId(i as u32))[eta.start + j] - mean[j]
    });
    let svd = x
        .thin_svd()
        .map_err(|e| anyhow::anyhow!("SVD failed: {e:?}"))?;
    let v = svd.V();
    Ok((0..n)
        .map(|i| {
            let c = |k: usize| (0..d).map(|j| x[(i, j)] * v[(j, k)]).sum::<f64>();
            (c(0), if d > 1 { c(1) } else { 0.0 })
        })
        .collect())
}

fn map_chart<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    map: &Map,
    coords: &[(f64, f64)],
    t: &Trajectory,
    title: &str,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let (xa, xb) = bounds(coords.iter().map(|c| c.0));
    let (ya, yb) = bounds(coords.iter().map(|c| c.1));
    let mut chart = chart(
        &root,
        title,
        (xa..xb, ya..yb),
        ("principal component 1", "principal component 2"),
    )?;
    chart.draw_series(map.edges().map(|(a, b)| {
        PathElement::new(
            vec![coords[a.index()], coords[b.index()]],
            RGBColor(150, 150, 150).stroke_width(1),
        )
    }))?;
    chart
        .draw_series(coords.iter().map(|&c| Circle::new(c, 2, BLUE.filled())))?
        .label(format!("{} nodes", map.node_count()))
        .legend(|(x, y)| Circle::new((x + 10, y), 3, BLUE.filled()));
    chart
        .draw_series(LineSeries::new(
            t.path.nodes.iter().map(|n| coords[n.index()]),
            RED.stroke_width(3),
        ))?
        .label(format!(
            "{} ({} points)",
            t.path.planner,
            t.path.nodes.len()
        ))
        .legend(line_key(RED.stroke_width(3)));
    legend(&mut chart)?;
    root.present()
}

fn training_chart<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    maps: &[(String, Map)],
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let t_max = maps
        .iter()
        .map(|(_, m)| m.stats().iterations)
        .max()
        .unwrap_or(1) as f64;
    let n_max = maps
        .iter()
        .flat_map(|(_, m)| m.stats().history.iter().map(|h| h.nodes))
        .max()
        .unwrap_or(1) as f64;
    let mut chart = chart(
        &root,
        "Nodes during training",
        (0f64..t_max, 0f64..n_max * 1.05),
        ("iteration t", "nodes"),
    )?;
    for (k, (name, map)) in maps.iter().enumerate() {
        let color = digit_color(k);
        chart
            .draw_series(LineSeries::new(
                map.stats()
                    .history
                    .iter()
                    .map(|h| (h.iteration as f64, h.nodes as f64)),
                color.stroke_width(2),
            ))?
            .label(name.clone())
            .legend(line_key(color));
    }
    legend(&mut chart)?;
    root.present()
}

fn cam_chart<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    cam: &Cam,
    title: &str,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let pts: Vec<(f64, f64)> = cam
        .pitch_curve()
        .iter()
        .map(|p| (p[0] * 1e3, p[1] * 1e3))
        .collect();
    let r = pts
        .iter()
        .map(|p| p.0.abs().max(p.1.abs()))
        .fold(0.0, f64::max)
        * 1.15;
    let mut chart = chart(&root, title, (-r..r, -r..r), ("x (mm)", "y (mm)"))?;
    chart
        .draw_series(LineSeries::new(pts.clone(), BLUE.stroke_width(2)))?
        .label("pitch curve")
        .legend(line_key(BLUE.stroke_width(2)));
    chart.draw_series(std::iter::once(Circle::new((0.0, 0.0), 4, BLACK.filled())))?;
    legend(&mut chart)?;
    root.present()
}

fn linearity_chart<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    curves: &[LinearityCurves],
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let (lo, hi) = bounds(
        curves
            .iter()
            .flat_map(|(_, c, p)| c.iter().chain(p).map(|v| v.1)),
    );
    let phi_max = curves
        .iter()
        .flat_map(|(_, c, _)| c.iter().map(|v| v.0))
        .fold(0.0, f64::max);
    let mut chart = chart(
        &root,
        "Joint angle minus linear, cam versus pulley",
        (0f64..phi_max, lo..hi),
        ("motor angle φ (°)", "θ(φ) − (θ_min + kφ), % of range"),
    )?;
    for (k, (name, cam, pulley)) in curves.iter().enumerate() {
        let color = digit_color(k);
        chart
            .draw_series(LineSeries::new(
                pulley.iter().copied(),
                color.stroke_width(2),
            ))?
            .label(format!("{name} pulley"))
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
        chart
            .draw_series(LineSeries::new(cam.iter().copied(), color.stroke_width(1)))?
            .label(format!("{name} cam"))
            .legend(line_key(color));
    }
    legend(&mut chart)?;
    root.present()
}

fn register_font() -> Result<()> {
    static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");
    // Registering twice (a second pipeline run in one process) is harmless.
    plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
        .map_err(|_| anyhow::anyhow!("the committed font cannot be loaded"))
}

pub(crate) fn run(options: &Options, planned: &[Planned]) -> Result<String> {
    register_font()?;
    let dir = options.out.join("plots");
    std::fs::create_dir_all(&dir)?;
    let mut links = Vec::new();
    let mut link = |name: &str, what: String| {
        links.push(format!(
            "- {what}: [PNG](plots/{name}.png), [SVG](plots/{name}.svg)"
        ))
    };
    let mut maps = Vec::new();
    for p in planned {
        let map = Map::load(&p.map)?;
        let t = &p.trajectory;
        let name = format!("angles-{}", p.label);
        let title = format!(
            "{}: joint angles, closed fist → open hand ({})",
            p.label, t.path.planner
        );
        render!(dir, name, (1000, 560), |root| angles_chart(root, t, &title));
        link(&name, format!("joint angles along {}", p.label));
        let name = format!("fingertips-{}", p.label);
        let title = format!("{}: fingertip paths, closed fist → open hand", p.label);
        render!(dir, name, (1500, 520), |root| fingertip_chart(
            root, t, &title
        ));
        link(&name, format!("fingertip paths (three views), {}", p.label));
        let coords = pca(&map)?;
        let name = format!("map-{}", p.label);
        let title = format!("{}: map nodes and edges, PCA of {}", p.label, POSITIONS);
        render!(dir, name, (900, 750), |root| map_chart(
            root, &map, &coords, t, &title
        ));
        link(&name, format!("map and trajectory (PCA), {}", p.label));
        maps.push((p.label.clone(), map));
    }
    render!(dir, "training", (900, 520), |root| training_chart(
        root, &maps
    ));
    link("training", "nodes during training".to_owned());

    let hand = Hand::kanguera();
    let params = CamParams::default();
    let joint = JointId::new(Digit::B, Joint::Theta3);
    let tendon = hand.tendon(joint, Cable::Flexor)?;
    let cam = Cam::design(&tendon, hand.limits(joint), &params)?;
    let title = format!("Cam of {joint} (flexor): pitch curve");
    render!(dir, "cam-profile", (700, 700), |root| cam_chart(
        root, &cam, &title
    ));
    link("cam-profile", format!("cam profile of {joint}"));
    let mut curves = Vec::new();
    for joint in [
        JointId::new(Digit::B, Joint::Theta2),
        JointId::new(Digit::B, Joint::Theta3),
        JointId::new(Digit::A, Joint::Theta4),
    ] {
        let limits = hand.limits(joint);
        let Drives { cam, pulley } = hand.drives(joint, Cable::Flexor, &params)?;
        let k = cam.ideal_ratio();
        let curve = |drive: &dyn Fn(f64) -> f64| -> Vec<(f64, f64)> {
            (0..=200)
                .map(|i| {
                    let phi = params.motor_range * f64::from(i) / 200.0;
                    (
                        phi.to_degrees(),
                        100.0 * (drive(phi) - limits.lower - k * phi) / limits.range(),
                    )
                })
                .collect()
        };
        let c = curve(&|phi| cam.joint_angle_for_displacement(cam.spool().displacement(phi)));
        let p = curve(&|phi| pulley.joint_angle_for_displacement(pulley.spool().displacement(phi)));
        curves.push((joint.to_string(), c, p));
    }
    render!(dir, "cam-vs-pulley", (900, 560), |root| linearity_chart(
        root, &curves
    ));
    link("cam-vs-pulley", "cam versus pulley linearity".to_owned());
    Ok(links.join("\n"))
}

/// The tip's path of each trajectory in two views (x–y from above, x–z from the side).
fn tip_path_chart<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    trajectories: &[Trajectory],
    title: &str,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let (top, body) = root.split_vertically(40);
    top.titled(title, ("sans-serif", 22))?;
    let panels = body.split_evenly((1, 2));
    for (panel, (axis, name)) in panels.iter().zip([(1usize, "y (m)"), (2, "z (m)")]) {
        let xs = trajectories
            .iter()
            .flat_map(|t| t.rows.iter().map(|r| r[0]));
        let ys = trajectories
            .iter()
            .flat_map(|t| t.rows.iter().map(move |r| r[axis]));
        let (xa, xb) = bounds(xs);
        let (ya, yb) = bounds(ys);
        let mut chart = chart(panel, "", (xa..xb, ya..yb), ("x (m)", name))?;
        for (k, t) in trajectories.iter().enumerate() {
            // The first plan wide and pale beneath, the next ones thin on top: paths
            // that coincide stay visible as such.
            let (color, width) = match k {
                0 => (RGBColor(240, 120, 120).to_rgba(), 6),
                1 => (RGBColor(30, 60, 160).to_rgba(), 2),
                2 => (RGBColor(20, 140, 60).to_rgba(), 3),
                _ => (RGBColor(200, 120, 0).to_rgba(), 2),
            };
            chart
                .draw_series(LineSeries::new(
                    t.rows.iter().map(|r| (r[0], r[axis])),
                    color.stroke_width(width),
                ))?
                .label(format!("{} ({} rows)", t.path.planner, t.rows.len()))
                .legend(line_key(color.stroke_width(width)));
            let first = &t.rows[0];
            let last = t.rows.last().expect("rows");
            chart.draw_series([Circle::new((first[0], first[axis]), 6, BLACK.filled())])?;
            chart.draw_series([Cross::new((last[0], last[axis]), 8, BLACK.stroke_width(3))])?;
        }
        legend(&mut chart)?;
    }
    root.present()
}

/// The second robot's plots: its map (PCA of η) under the diffusion plan, and the
/// tip's path of every plan. Returns the report's links (relative to the output folder).
pub(crate) fn robot(
    options: &Options,
    map: &Map,
    trajectories: &[Trajectory],
    dir: &std::path::Path,
) -> Result<String> {
    register_font()?;
    let coords = pca(map)?;
    let eta = map
        .layout()
        .group(map.params().given().eta)
        .name()
        .to_owned();
    let title = format!("Panda: map nodes and edges, PCA of {eta}");
    render!(dir, "panda-map", (900, 750), |root| map_chart(
        root,
        map,
        &coords,
        &trajectories[0],
        &title
    ));
    render!(dir, "panda-tip-paths", (1400, 620), |root| tip_path_chart(
        root,
        trajectories,
        "Panda: the tool centre point along each plan (start ●, target ✕)"
    ));
    let rel = dir
        .strip_prefix(&options.out)
        .unwrap_or(dir)
        .display()
        .to_string();
    Ok(format!(
        "![The Panda map](./{rel}/panda-map.png)\n\n![The Panda's tip paths](./{rel}/panda-tip-paths.png)\n\n\
         - map and diffusion plan (PCA): [PNG]({rel}/panda-map.png), [SVG]({rel}/panda-map.svg)\n\
         - tip paths: [PNG]({rel}/panda-tip-paths.png), [SVG]({rel}/panda-tip-paths.svg)"
    ))
}
