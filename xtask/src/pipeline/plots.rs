//! Stage 5: plots, each as PNG and SVG, drawn with plotters and the DejaVu Sans font
//! committed under `xtask/assets` (no system fonts needed).

use super::Options;
use anyhow::{Context, Result};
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
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .draw()?;
    Ok(chart)
}

/// An axis label: as few decimals as the value needs (at most 4), never `-0`, and no
/// `.0` on whole numbers (`6000`, not `6000.0`).
fn tick(v: &f64) -> String {
    let mut s = format!("{v:.4}");
    if s.contains('.') {
        s = s.trim_end_matches('0').trim_end_matches('.').to_owned();
    }
    if s == "-0" { "0".to_owned() } else { s }
}

/// Draws the legend box of a chart.
fn legend<'a, DB: DrawingBackend + 'a>(chart: &mut Chart<'a, DB>) -> DrawResult<DB> {
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
}

/// Draws the legend box of a chart at `position`.
fn legend_at<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    position: SeriesLabelPosition,
) -> DrawResult<DB> {
    chart
        .configure_series_labels()
        .position(position)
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

/// Five colours that read on white and apart from each other (no yellow).
fn digit_color(d: usize) -> RGBAColor {
    const COLORS: [RGBColor; 5] = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(148, 103, 189),
        RGBColor(255, 127, 14),
    ];
    COLORS[d % COLORS.len()].to_rgba()
}

fn bounds(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let pad = ((hi - lo) * 0.05).max(1e-9);
    (lo - pad, hi + pad)
}

/// The line of θ1..θ4 in the joint-angle plots: a colour and a dash pattern each, so the
/// four tell apart in colour and in black and white.
fn theta_style(k: usize) -> (RGBColor, u32, Option<(u32, u32)>) {
    match k {
        0 => (RGBColor(31, 119, 180), 2, None),
        1 => (RGBColor(214, 39, 40), 2, None),
        2 => (RGBColor(44, 160, 44), 2, Some((10, 5))),
        _ => (RGBColor(148, 103, 189), 2, Some((3, 4))),
    }
}

/// Draws `points` in the style of joint `k` ([`theta_style`]).
fn theta_series<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    points: Vec<(f64, f64)>,
    k: usize,
) -> DrawResult<DB> {
    let (color, width, dash) = theta_style(k);
    let style = color.stroke_width(width);
    match dash {
        None => chart
            .draw_series(LineSeries::new(points, style))
            .map(|_| ()),
        Some((on, off)) => chart
            .draw_series(DashedLineSeries::new(points, on, off, style))
            .map(|_| ()),
    }
}

/// The legend of the four joint styles in a cell of its own: `label(k)` beside each
/// line, `note` below.
fn theta_key<DB: DrawingBackend>(
    key: &DrawingArea<DB, Shift>,
    label: impl Fn(usize) -> String,
    note: &str,
) -> DrawResult<DB> {
    for k in 0..4 {
        let (color, width, dash) = theta_style(k);
        let y = 40 + 34 * k as i32;
        let style = color.stroke_width(width);
        let line = vec![(40, y), (110, y)];
        match dash {
            None => key.draw(&PathElement::new(line, style))?,
            Some((on, off)) => key.draw(&plotters::element::DashedPathElement::new(
                line, on, off, style,
            ))?,
        }
        key.draw(&Text::new(label(k), (122, y - 9), ("sans-serif", 18)))?;
    }
    key.draw(&Text::new(note, (40, 40 + 34 * 4), ("sans-serif", 14)))
}

/// One of the per-digit quantities of the hand's rows: where its 20 columns start, the
/// unit conversion, the axis label and the legend's names.
struct DigitColumns {
    first: &'static str,
    convert: fn(f64) -> f64,
    unit: &'static str,
    name: &'static str,
}

const ANGLE_COLUMNS: DigitColumns = DigitColumns {
    first: "A.theta1",
    convert: f64::to_degrees,
    unit: "angle (°)",
    name: "θ",
};

const TORQUE_COLUMNS: DigitColumns = DigitColumns {
    first: "A.tau1",
    convert: |v| v * 1e3,
    unit: "torque (mN·m)",
    name: "τ",
};

fn angles_chart<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    t: &Trajectory,
    title: &str,
    what: &DigitColumns,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 22))?;
    let start = t
        .columns()
        .iter()
        .position(|c| c == what.first)
        .unwrap_or(15);
    let cells = root.split_evenly((3, 2));
    let steps = t.rows().len().saturating_sub(1).max(1) as f64;
    for (d, cell) in cells.iter().take(5).enumerate() {
        let column = |k: usize| start + 4 * d + k;
        let (lo, hi) = bounds(
            t.rows()
                .iter()
                .flat_map(|r| (0..4).map(move |k| (what.convert)(r[column(k)]))),
        );
        let mut chart = chart(
            cell,
            &format!("digit {}", Digit::ALL[d]),
            (0f64..steps, lo..hi),
            ("trajectory row", what.unit),
        )?;
        for k in 0..4 {
            let points: Vec<(f64, f64)> = t
                .rows()
                .iter()
                .enumerate()
                .map(|(i, r)| (i as f64, (what.convert)(r[column(k)])))
                .collect();
            theta_series(&mut chart, points, k)?;
        }
    }
    // The sixth cell: the legend, off the data.
    theta_key(
        &cells[5],
        |k| format!("{}{}", what.name, k + 1),
        "joint 1 abduction; joint 4 coupled to joint 3 on the fingers",
    )?;
    root.present()
}

/// The motors along a trajectory against its time: one panel per digit, a line per
/// actuated joint's motor (the styles of [`theta_style`]).
fn motors_chart<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    t: &Trajectory,
    motors: &[Vec<f64>],
    joints: &[JointId],
    title: &str,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 22))?;
    let times: Vec<f64> = match t.times() {
        Some(ts) => ts.to_vec(),
        None => (0..t.rows().len()).map(|i| i as f64).collect(),
    };
    let x_desc = if t.times().is_some() {
        "time (s)"
    } else {
        "trajectory row"
    };
    let end = times.last().copied().unwrap_or(1.0).max(1e-9);
    let cells = root.split_evenly((3, 2));
    for (d, cell) in cells.iter().take(5).enumerate() {
        let mine: Vec<usize> = (0..joints.len())
            .filter(|&m| joints[m].digit == Digit::ALL[d])
            .collect();
        let (lo, hi) = bounds(
            motors
                .iter()
                .flat_map(|row| mine.iter().map(move |&m| row[m].to_degrees())),
        );
        let mut chart = chart(
            cell,
            &format!("digit {}: motors", Digit::ALL[d]),
            (0f64..end, lo..hi),
            (x_desc, "motor angle (°)"),
        )?;
        for &m in &mine {
            let points: Vec<(f64, f64)> = times
                .iter()
                .zip(motors)
                .map(|(&x, row)| (x, row[m].to_degrees()))
                .collect();
            theta_series(&mut chart, points, joints[m].joint.index())?;
        }
    }
    theta_key(
        &cells[5],
        |k| format!("motor of θ{}", k + 1),
        "flexor cams; a finger's θ4 follows θ3 (no motor)",
    )?;
    root.present()
}

/// Digit `d`'s colour at fraction `f` of a plan: pale at its first step, full at its
/// last (each digit keeps its own hue, so five paths stay apart).
fn step_color(d: usize, f: f64) -> RGBColor {
    let f = f.clamp(0.0, 1.0);
    let base = digit_color(d);
    let pale = 0.8 * (1.0 - f);
    let lerp = |c: u8| (f64::from(c) + (255.0 - f64::from(c)) * pale).round() as u8;
    RGBColor(lerp(base.0), lerp(base.1), lerp(base.2))
}

/// Every fingertip's path from the side (x–z), each digit in its colour from pale (first
/// step) to full (last), with a black dot at each quarter of the plan, so that digits
/// opening one after another (sim 1) and together (sim 2) look different.
fn tips_by_step_chart<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    t: &Trajectory,
    title: &str,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let mm = |v: f64| v * 1e3;
    let (xa, xb) = bounds(
        t.rows()
            .iter()
            .flat_map(|r| (0..5).map(move |d| mm(r[3 * d]))),
    );
    let (ya, yb) = bounds(
        t.rows()
            .iter()
            .flat_map(|r| (0..5).map(move |d| mm(r[3 * d + 2]))),
    );
    // Room above the data for the legend.
    let yb = yb + 0.32 * (yb - ya);
    let mut chart = chart(&root, title, (xa..xb, ya..yb), ("x (mm)", "z (mm)"))?;
    let last = t.rows().len().saturating_sub(1).max(1);
    for d in 0..5 {
        chart
            .draw_series(t.rows().iter().enumerate().map(|(i, r)| {
                Circle::new(
                    (mm(r[3 * d]), mm(r[3 * d + 2])),
                    2,
                    step_color(d, i as f64 / last as f64).filled(),
                )
            }))?
            .label(format!("{}: pale → full, first → last step", Digit::ALL[d]))
            .legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + Circle::new((2, 0), 3, step_color(d, 0.0).filled())
                    + Circle::new((10, 0), 3, step_color(d, 0.5).filled())
                    + Circle::new((18, 0), 3, step_color(d, 1.0).filled())
            });
    }
    let quarters: Vec<usize> = (1..4).map(|q| q * last / 4).collect();
    chart
        .draw_series(quarters.iter().flat_map(|&i| {
            let r = &t.rows()[i];
            (0..5).map(move |d| Circle::new((mm(r[3 * d]), mm(r[3 * d + 2])), 4, BLACK.filled()))
        }))?
        .label("¼, ½ and ¾ of the plan's steps")
        .legend(|(x, y)| Circle::new((x + 10, y), 4, BLACK.filled()));
    legend_at(&mut chart, SeriesLabelPosition::UpperMiddle)?;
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
            t.rows()
                .iter()
                .flat_map(|r| (0..5).map(move |d| mm(r[3 * d + a]))),
        );
        let (ya, yb) = bounds(
            t.rows()
                .iter()
                .flat_map(|r| (0..5).map(move |d| mm(r[3 * d + b]))),
        );
        // The first panel keeps room above its data for the legend.
        let legend_room = a == 0 && b == 1;
        let yb = if legend_room {
            yb + 0.45 * (yb - ya)
        } else {
            yb
        };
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
                    t.rows()
                        .iter()
                        .map(|r| (mm(r[3 * d + a]), mm(r[3 * d + b]))),
                    color.stroke_width(2),
                ))?
                .label(Digit::ALL[d].to_string())
                .legend(line_key(color));
        }
        if legend_room {
            legend_at(&mut chart, SeriesLabelPosition::UpperMiddle)?;
        }
    }
    root.present()
}

/// Nodes projected on the first two principal components of their η columns (nalgebra's SVD).
/// Each node's first two principal coordinates, and each component's share of the variance.
type Projection = (Vec<(f64, f64)>, [f64; 2]);

/// The nodes' η vectors projected on their first two principal components, and the
/// share of the variance each component explains.
fn pca(map: &Map) -> Result<Projection> {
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
    let x = nalgebra::DMatrix::<f64>::from_fn(n, d, |i, j| {
        map.weight(stragen_map::NodeId(i as u32))[eta.start + j] - mean[j]
    });
    let svd = x.clone().svd(false, true);
    let v_t = svd
        .v_t
        .ok_or_else(|| anyhow::anyhow!("the SVD gave no right singular vectors"))?;
    let s = &svd.singular_values;
    // Components by decreasing singular value, each signed so that its largest entry is
    // positive (a plot that does not flip from one build to the next).
    let mut order: Vec<usize> = (0..s.len()).collect();
    order.sort_by(|&a, &b| s[b].total_cmp(&s[a]));
    let axis = |k: usize| -> Vec<f64> {
        let Some(&row) = order.get(k) else {
            return vec![0.0; d];
        };
        let v: Vec<f64> = (0..d).map(|j| v_t[(row, j)]).collect();
        let big = v
            .iter()
            .copied()
            .fold(0.0, |m: f64, a| if a.abs() > m.abs() { a } else { m });
        v.into_iter()
            .map(|a| if big < 0.0 { -a } else { a })
            .collect()
    };
    let (v0, v1) = (axis(0), axis(1));
    let total: f64 = s.iter().map(|a| a * a).sum();
    let share = |k: usize| match order.get(k) {
        Some(&row) if total > 0.0 => s[row] * s[row] / total,
        _ => 0.0,
    };
    let coords = (0..n)
        .map(|i| {
            let c = |v: &[f64]| (0..d).map(|j| x[(i, j)] * v[j]).sum::<f64>();
            (c(&v0), c(&v1))
        })
        .collect();
    Ok((coords, [share(0), share(1)]))
}

/// A chart over a [`Projection`]'s coordinates, the axes saying each component's share
/// of the variance, with `headroom` (a fraction of the height) above the data for a legend.
fn pca_chart<'a, DB: DrawingBackend>(
    root: &'a DrawingArea<DB, Shift>,
    title: &str,
    (coords, share): &Projection,
    headroom: f64,
) -> Result<Chart<'a, DB>, DrawingAreaErrorKind<DB::ErrorType>> {
    let (xa, xb) = bounds(coords.iter().map(|c| c.0));
    let (ya, yb) = bounds(coords.iter().map(|c| c.1));
    chart(
        root,
        title,
        (xa..xb, ya..yb + headroom * (yb - ya)),
        (
            &format!(
                "principal component 1 ({:.1} % of the variance)",
                100.0 * share[0]
            ),
            &format!("principal component 2 ({:.1} %)", 100.0 * share[1]),
        ),
    )
}

fn map_chart<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    map: &Map,
    projection: &Projection,
    t: &Trajectory,
    title: &str,
    (start, target): (&str, &str),
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let coords = &projection.0;
    // Room above the data for the legend.
    let mut chart = pca_chart(&root, title, projection, 0.18)?;
    let gray = RGBColor(150, 150, 150);
    chart
        .draw_series(map.edges().map(|(a, b)| {
            PathElement::new(
                vec![coords[a.index()], coords[b.index()]],
                gray.stroke_width(1),
            )
        }))?
        .label(format!("{} edges", map.edge_count()))
        .legend(line_key(gray.stroke_width(1)));
    // The nodes light, beneath; the plan on top of them, its ends marked (on these
    // chains the plan passes every node, so drawn under them it would vanish).
    let node = RGBColor(120, 150, 220);
    chart
        .draw_series(coords.iter().map(|&c| Circle::new(c, 2, node.filled())))?
        .label(format!("{} nodes", map.node_count()))
        .legend(move |(x, y)| Circle::new((x + 10, y), 3, node.filled()));
    let path = RGBColor(200, 30, 30);
    chart
        .draw_series(LineSeries::new(
            t.path().nodes.iter().map(|n| coords[n.index()]),
            path.stroke_width(2),
        ))?
        .label(format!(
            "{} plan ({} points{})",
            t.path().planner,
            t.path().nodes.len(),
            if t.path().nodes.len() == map.node_count() {
                ": every node"
            } else {
                ""
            }
        ))
        .legend(line_key(path.stroke_width(2)));
    let first = coords[t.path().nodes[0].index()];
    let last = coords[t.path().nodes[t.path().hops].index()];
    chart
        .draw_series(std::iter::once(Circle::new(first, 6, BLACK.filled())))?
        .label(start)
        .legend(|(x, y)| Circle::new((x + 10, y), 5, BLACK.filled()));
    chart
        .draw_series(std::iter::once(Cross::new(last, 7, BLACK.stroke_width(3))))?
        .label(target)
        .legend(|(x, y)| Cross::new((x + 10, y), 5, BLACK.stroke_width(3)));
    legend_at(&mut chart, SeriesLabelPosition::UpperMiddle)?;
    root.present()
}

/// A map's nodes coloured by connected component (sizes in the legend), its edges grey.
fn components_chart<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    map: &Map,
    projection: &Projection,
    title: &str,
) -> DrawResult<DB> {
    let coords = &projection.0;
    const TAB10: [RGBColor; 10] = [
        RGBColor(31, 119, 180),
        RGBColor(255, 127, 14),
        RGBColor(44, 160, 44),
        RGBColor(214, 39, 40),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        RGBColor(127, 127, 127),
        RGBColor(188, 189, 34),
        RGBColor(23, 190, 207),
    ];
    root.fill(&WHITE)?;
    let (labels, count) = map.components();
    let mut chart = pca_chart(&root, title, projection, 0.45)?;
    let gray = RGBColor(170, 170, 170);
    chart.draw_series(map.edges().map(|(a, b)| {
        PathElement::new(
            vec![coords[a.index()], coords[b.index()]],
            gray.stroke_width(1),
        )
    }))?;
    let mut sizes = vec![0usize; count];
    for &l in &labels {
        sizes[l as usize] += 1;
    }
    for c in 0..count {
        let color = TAB10[c % TAB10.len()];
        chart
            .draw_series(
                labels
                    .iter()
                    .enumerate()
                    .filter(|(_, l)| **l as usize == c)
                    .map(|(i, _)| Circle::new(coords[i], 3, color.filled())),
            )?
            .label(format!("component {c}: {} nodes", sizes[c]))
            .legend(move |(x, y)| Circle::new((x + 10, y), 4, color.filled()));
    }
    legend_at(&mut chart, SeriesLabelPosition::UpperMiddle)?;
    root.present()
}

/// The trained map and each pruning of it, on the trained map's projection: nodes and
/// edges kept in blue and grey, those a pruning removed in red.
fn pruning_chart<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    trained: &Map,
    pruned: &[(String, Map)],
    projection: &Projection,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let coords = &projection.0;
    let panels = root.split_evenly((1, 1 + pruned.len()));
    let gray = RGBColor(160, 160, 160);
    let removed = RGBColor(214, 39, 40);
    let blue = RGBColor(31, 119, 180);
    // Each pruned node's index in the trained map (pruning keeps vectors as they are and
    // renumbers the survivors in order).
    let mut by_vector: std::collections::HashMap<Vec<u64>, usize> =
        std::collections::HashMap::new();
    for n in trained.node_ids() {
        let key = trained.weight(n).iter().map(|v| v.to_bits()).collect();
        by_vector.insert(key, n.index());
    }
    for (k, panel) in panels.iter().enumerate() {
        // Each trained node's component in this panel's map (`None`: removed).
        let mut component: Vec<Option<u32>> = vec![Some(0); trained.node_count()];
        let (title, kept_nodes, kept_edges): (
            String,
            Vec<bool>,
            std::collections::HashSet<(usize, usize)>,
        ) = if k == 0 {
            (
                format!(
                    "as trained: {} nodes, {} edges",
                    trained.node_count(),
                    trained.edge_count()
                ),
                vec![true; trained.node_count()],
                trained
                    .edges()
                    .map(|(a, b)| (a.index(), b.index()))
                    .collect(),
            )
        } else {
            let (label, map) = &pruned[k - 1];
            let index: Vec<usize> = map
                .node_ids()
                .map(|n| {
                    let key: Vec<u64> = map.weight(n).iter().map(|v| v.to_bits()).collect();
                    by_vector
                        .get(&key)
                        .copied()
                        .ok_or_else(|| DrawingAreaErrorKind::LayoutError)
                })
                .collect::<Result<_, _>>()?;
            let mut kept = vec![false; trained.node_count()];
            for &i in &index {
                kept[i] = true;
            }
            let edges = map
                .edges()
                .map(|(a, b)| {
                    let (a, b) = (index[a.index()], index[b.index()]);
                    (a.min(b), a.max(b))
                })
                .collect();
            let (labels, components) = map.components();
            component = vec![None; trained.node_count()];
            for (i, &c) in index.iter().zip(&labels) {
                component[*i] = Some(c);
            }
            (
                format!(
                    "{label}: −{} nodes, −{} edges, {components} component{}",
                    trained.node_count() - map.node_count(),
                    trained.edge_count() - map.edge_count(),
                    if components == 1 { "" } else { "s" }
                ),
                kept,
                edges,
            )
        };
        let mut chart = pca_chart(panel, &title, projection, 0.3)?;
        let (mut kept_edge_count, mut removed_edge_count) = (0, 0);
        let mut kept_lines = Vec::new();
        let mut removed_lines = Vec::new();
        for (a, b) in trained.edges() {
            let (a, b) = (a.index(), b.index());
            let line = vec![coords[a], coords[b]];
            if kept_edges.contains(&(a.min(b), a.max(b))) {
                kept_edge_count += 1;
                kept_lines.push(line);
            } else {
                removed_edge_count += 1;
                removed_lines.push(line);
            }
        }
        chart
            .draw_series(
                kept_lines
                    .into_iter()
                    .map(|l| PathElement::new(l, gray.stroke_width(1))),
            )?
            .label(format!("{kept_edge_count} edges kept"))
            .legend(line_key(gray.stroke_width(1)));
        chart
            .draw_series(
                kept_nodes
                    .iter()
                    .enumerate()
                    .filter(|(_, k)| **k)
                    .map(|(i, _)| Circle::new(coords[i], 2, blue.filled())),
            )?
            .label(format!(
                "{} nodes kept",
                kept_nodes.iter().filter(|k| **k).count()
            ))
            .legend(move |(x, y)| Circle::new((x + 10, y), 3, blue.filled()));
        if k > 0 {
            // Removed edges thin (most ran beside the chain); the cuts — where the
            // trained map's edges joined what are now two components — marked large.
            let faint = removed.mix(0.5);
            chart
                .draw_series(
                    removed_lines
                        .into_iter()
                        .map(|l| PathElement::new(l, faint.stroke_width(1))),
                )?
                .label(format!("{removed_edge_count} edges removed"))
                .legend(line_key(faint.stroke_width(1)));
            // One cut per pair of components the trained map joined (directly, or
            // through a removed node), marked where the joining edges were.
            let mut joined: std::collections::BTreeMap<(u32, u32), Vec<(f64, f64)>> =
                std::collections::BTreeMap::new();
            for (a, b) in trained.edges() {
                let (a, b) = (a.index(), b.index());
                if let (Some(x), Some(y)) = (component[a], component[b])
                    && x != y
                {
                    joined.entry((x.min(y), x.max(y))).or_default().push((
                        0.5 * (coords[a].0 + coords[b].0),
                        0.5 * (coords[a].1 + coords[b].1),
                    ));
                }
            }
            for n in trained.node_ids() {
                if component[n.index()].is_some() {
                    continue;
                }
                let mut near: Vec<u32> = trained
                    .neighbor_indices(n)
                    .iter()
                    .filter_map(|&m| component[m as usize])
                    .collect();
                near.sort_unstable();
                near.dedup();
                for (i, &x) in near.iter().enumerate() {
                    for &y in &near[i + 1..] {
                        joined.entry((x, y)).or_default().push(coords[n.index()]);
                    }
                }
            }
            let cuts: Vec<(f64, f64)> = joined
                .values()
                .map(|at| {
                    let n = at.len() as f64;
                    (
                        at.iter().map(|c| c.0).sum::<f64>() / n,
                        at.iter().map(|c| c.1).sum::<f64>() / n,
                    )
                })
                .collect();
            let ring = RGBColor(0, 0, 0);
            if !cuts.is_empty() {
                chart
                    .draw_series(
                        cuts.iter()
                            .map(|&c| Circle::new(c, 9, ring.stroke_width(2))),
                    )?
                    .label(format!("{} cuts between components", cuts.len()))
                    .legend(move |(x, y)| Circle::new((x + 10, y), 6, ring.stroke_width(2)));
            }
            chart
                .draw_series(
                    kept_nodes
                        .iter()
                        .enumerate()
                        .filter(|(_, k)| !**k)
                        .map(|(i, _)| Cross::new(coords[i], 5, removed.stroke_width(2))),
                )?
                .label(format!(
                    "{} nodes removed",
                    kept_nodes.iter().filter(|k| !**k).count()
                ))
                .legend(move |(x, y)| Cross::new((x + 10, y), 5, removed.stroke_width(2)));
        }
        legend_at(&mut chart, SeriesLabelPosition::UpperMiddle)?;
    }
    root.present()
}

/// Each column's validation error, one panel per group: the mean and the largest over
/// the draws, % of the column's range.
fn validation_chart<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    map: &Map,
    v: &stragen_map::Validation,
    title: &str,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let (top, rest) = root.split_vertically(40);
    top.draw(&Text::new(
        title.to_owned(),
        (20, 10),
        ("sans-serif", 22).into_font(),
    ))?;
    let groups = map.layout().groups();
    let panels = rest.split_evenly((groups.len(), 1));
    let top_value = v
        .columns
        .iter()
        .map(|c| c.max_percent)
        .fold(0.0_f64, f64::max)
        .max(1e-6)
        * 1.3;
    for (g, panel) in groups.iter().zip(&panels) {
        let columns = &v.columns[g.range()];
        let n = columns.len();
        let mut chart = ChartBuilder::on(panel)
            .margin(8)
            .x_label_area_size(30)
            .y_label_area_size(60)
            .caption(
                format!(
                    "{} (e on the group: {:.4})",
                    g.name(),
                    v.groups
                        .iter()
                        .find(|x| x.name == g.name())
                        .map_or(f64::NAN, |x| x.mean_error)
                ),
                ("sans-serif", 17),
            )
            .build_cartesian_2d(-0.5..(n as f64 - 0.5), 0.0..top_value)?;
        let names: Vec<String> = columns.iter().map(|c| c.name.clone()).collect();
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(n)
            .x_label_formatter(&|x: &f64| {
                let k = x.round();
                if (x - k).abs() < 1e-6 && k >= 0.0 && (k as usize) < names.len() {
                    names[k as usize].clone()
                } else {
                    String::new()
                }
            })
            .x_label_style(("sans-serif", 11))
            .y_desc("% of the column's range")
            .y_label_formatter(&tick)
            .label_style(("sans-serif", 13))
            .draw()?;
        let largest = RGBColor(214, 39, 40).mix(0.35);
        let mean = RGBColor(31, 119, 180);
        chart
            .draw_series(columns.iter().enumerate().map(|(k, c)| {
                Rectangle::new(
                    [(k as f64 - 0.4, 0.0), (k as f64 + 0.4, c.max_percent)],
                    largest.filled(),
                )
            }))?
            .label("largest over the draws")
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 18, y + 5)], largest.filled()));
        chart
            .draw_series(columns.iter().enumerate().map(|(k, c)| {
                Rectangle::new(
                    [(k as f64 - 0.2, 0.0), (k as f64 + 0.2, c.mean_percent)],
                    mean.filled(),
                )
            }))?
            .label("mean")
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 18, y + 5)], mean.filled()));
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 13))
            .draw()?;
    }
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

/// Cam deviations below this (% of range) are drawn at it on the log scale.
const LOG_FLOOR: f64 = 1e-14;

fn linearity_chart<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    curves: &[LinearityCurves],
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let root = root.titled(
        "Joint angle minus linear in the motor angle: pulley (left) and cam (right, log scale)",
        ("sans-serif", 20),
    )?;
    let (left, right) = root.split_horizontally(root.dim_in_pixel().0 / 2);
    let phi_max = curves
        .iter()
        .flat_map(|(_, c, _)| c.iter().map(|v| v.0))
        .fold(0.0, f64::max);
    let (lo, hi) = bounds(curves.iter().flat_map(|(_, _, p)| p.iter().map(|v| v.1)));
    let mut pulley = chart(
        &left,
        "constant-radius pulley",
        (0f64..phi_max, lo..hi),
        ("motor angle φ (°)", "θ(φ) − (θ_min + kφ), % of range"),
    )?;
    for (k, (name, _, p)) in curves.iter().enumerate() {
        let color = digit_color(k);
        pulley
            .draw_series(LineSeries::new(p.iter().copied(), color.stroke_width(2)))?
            .label(name.clone())
            .legend(line_key(color.stroke_width(2)));
    }
    pulley
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    let top = curves
        .iter()
        .flat_map(|(_, c, _)| c.iter().map(|v| v.1.abs()))
        .fold(LOG_FLOOR, f64::max)
        * 1e3;
    let mut cam = ChartBuilder::on(&right)
        .caption("designed cam, |deviation|", ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0f64..phi_max, (LOG_FLOOR..top).log_scale())?;
    cam.configure_mesh()
        .x_desc("motor angle φ (°)")
        .y_desc("|θ(φ) − (θ_min + kφ)|, % of range")
        .x_label_formatter(&tick)
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .draw()?;
    for (k, (name, c, _)) in curves.iter().enumerate() {
        let color = digit_color(k);
        cam.draw_series(LineSeries::new(
            c.iter().map(|&(phi, d)| (phi, d.abs().max(LOG_FLOOR))),
            color.stroke_width(2),
        ))?
        .label(name.clone())
        .legend(line_key(color.stroke_width(2)));
    }
    cam.configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    right.draw(&Text::new(
        format!("values below {LOG_FLOOR:.0e} % drawn at it"),
        (90, 60),
        ("sans-serif", 13),
    ))?;
    root.present()
}

fn register_font() -> Result<()> {
    static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");
    // Registering twice (a second pipeline run in one process) is harmless.
    plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
        .map_err(|_| anyhow::anyhow!("the committed font cannot be loaded"))
}

pub(crate) fn run(
    options: &Options,
    planned: &[Planned],
    built: &[super::maps::Built],
) -> Result<String> {
    register_font()?;
    let dir = options.out.join("plots");
    std::fs::create_dir_all(&dir)?;
    let mut links = Vec::new();
    // A plot in the report: the image in place, its caption, the SVG beside it; with
    // no file name, a note instead.
    let mut link = |name: &str, what: String| {
        links.push(if name.is_empty() {
            format!("*{what}.*")
        } else {
            format!(
                "![{what}](plots/{name}.png)\n\n*{}* ([SVG](plots/{name}.svg))",
                capitalized(&what)
            )
        })
    };
    let mut maps = Vec::new();
    let mut drawn: Vec<(String, Vec<u8>)> = Vec::new(); // (label, the map's export)
    for p in planned {
        let map = Map::load(&p.map)?;
        let t = &p.trajectory;
        // Two maps that are one — the same nodes, vectors and edges (pruning removed
        // nothing either way; only the recorded options differ): plotted once.
        let bytes = stragen_map::export::to_json(&map).to_string().into_bytes();
        if let Some((first, _)) = drawn.iter().find(|(_, b)| *b == bytes) {
            let note = format!(
                "{}: the same nodes and edges as {first} (pruning removed nothing either way), so the same trajectory: see its plots",
                p.label
            );
            link("", note.clone());
            continue;
        }
        drawn.push((p.label.clone(), bytes));
        let name = format!("angles-{}", p.label);
        let title = format!(
            "{}: joint angles, closed fist → open hand ({})",
            p.label,
            t.path().planner
        );
        render!(dir, name, (1100, 900), |root| angles_chart(
            root,
            t,
            &title,
            &ANGLE_COLUMNS
        ));
        link(&name, format!("joint angles along {}", p.label));
        let name = format!("torques-{}", p.label);
        let title = format!(
            "{}: static joint torques, closed fist → open hand ({})",
            p.label,
            t.path().planner
        );
        render!(dir, name, (1100, 900), |root| angles_chart(
            root,
            t,
            &title,
            &TORQUE_COLUMNS
        ));
        link(&name, format!("joint torques along {}", p.label));
        let drives = kanguera_data::MotorDrives::flexors(
            &Hand::kanguera(),
            &kanguera_model::CamParams::default(),
        )?;
        let motors = drives.motor_angles(t.columns(), t.rows())?;
        let joints: Vec<JointId> = drives.drives().iter().map(|(j, _)| *j).collect();
        let name = format!("motors-{}", p.label);
        let title = format!(
            "{}: motor angles against time, closed fist → open hand",
            p.label
        );
        render!(dir, name, (1100, 900), |root| motors_chart(
            root, t, &motors, &joints, &title
        ));
        link(
            &name,
            format!("motor angles against time along {}", p.label),
        );
        let name = format!("fingertips-{}", p.label);
        let title = format!("{}: fingertip paths, closed fist → open hand", p.label);
        render!(dir, name, (1500, 520), |root| fingertip_chart(
            root, t, &title
        ));
        link(&name, format!("fingertip paths (three views), {}", p.label));
        let name = format!("tips-by-step-{}", p.label);
        let title = format!("{}: fingertips from the side, coloured by step", p.label);
        render!(dir, name, (900, 650), |root| tips_by_step_chart(
            root, t, &title
        ));
        link(
            &name,
            format!("fingertip paths coloured by step, {}", p.label),
        );
        let coords = pca(&map)?;
        let name = format!("map-{}", p.label);
        let title = format!("{}: map nodes and edges, PCA of {}", p.label, POSITIONS);
        render!(dir, name, (900, 750), |root| map_chart(
            root,
            &map,
            &coords,
            t,
            &title,
            ("start: the closed fist", "target: the open hand")
        ));
        link(&name, format!("map and trajectory (PCA), {}", p.label));
        maps.push((p.label.clone(), map));
    }
    // The headline finding: the paper's pruning cuts the parallel set's map apart.
    let paper_sim2 = options.out.join("maps/sim2.stragen");
    if paper_sim2.exists() {
        let map = Map::load(&paper_sim2)?;
        let (_, count) = map.components();
        let coords = pca(&map)?;
        let title = format!("sim2, the paper's pruning: {count} components (PCA of {POSITIONS})");
        render!(dir, "map-sim2-components", (900, 750), |root| {
            components_chart(root, &map, &coords, &title)
        });
        link(
            "map-sim2-components",
            format!("sim2 pruned by the paper's rule, coloured by component ({count})"),
        );
    }
    // Each set's map before and after each pruning, on the trained map's projection.
    for name in ["sim1", "sim2"] {
        let Some(first) = built.iter().find(|b| b.name == name) else {
            continue;
        };
        let trained = Map::load(&first.trained)?;
        let pruned = built
            .iter()
            .filter(|b| b.name == name)
            .map(|b| {
                let label = if b.preserve {
                    "preserve"
                } else {
                    "paper's rule"
                };
                Ok((label.to_owned(), Map::load(&b.path)?))
            })
            .collect::<Result<Vec<_>>>()?;
        let projection = pca(&trained)?;
        let file = format!("pruning-{name}");
        render!(dir, file, (1950, 650), |root| pruning_chart(
            root,
            &trained,
            &pruned,
            &projection
        ));
        link(
            &file,
            format!("{name} before and after pruning, both rules (PCA of {POSITIONS})"),
        );
    }
    // Validation error per column, for each map plotted above.
    for b in built {
        let label = format!("{}{}", b.name, if b.preserve { "-preserve" } else { "" });
        if !maps.iter().any(|(l, _)| *l == label) && b.name != "sim2" {
            continue;
        }
        let map = Map::load(&b.path)?;
        let file = format!("validation-{label}");
        let title = format!(
            "{label}: validation error per column ({} draws; e = {:.6})",
            b.validation.iterations, b.validation.error
        );
        render!(dir, file, (1300, 1000), |root| validation_chart(
            root,
            &map,
            &b.validation,
            &title
        ));
        link(&file, format!("validation error per column, {label}"));
    }
    // Training does not depend on the pruning rule: each set's curve named by its set.
    let by_set: Vec<(String, Map)> = maps
        .iter()
        .map(|(label, map)| (label.trim_end_matches("-preserve").to_owned(), map.clone()))
        .collect();
    render!(dir, "training", (900, 520), |root| training_chart(
        root, &by_set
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
    render!(dir, "cam-vs-pulley", (1300, 560), |root| linearity_chart(
        root, &curves
    ));
    link("cam-vs-pulley", "cam versus pulley linearity".to_owned());
    Ok(links.join("\n\n"))
}

/// `what` with its first letter in capitals, as a caption starts.
fn capitalized(what: &str) -> String {
    let mut chars = what.chars();
    chars
        .next()
        .map_or_else(String::new, |c| c.to_uppercase().chain(chars).collect())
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
            .flat_map(|t| t.rows().iter().map(|r| r[0]));
        let ys = trajectories
            .iter()
            .flat_map(|t| t.rows().iter().map(move |r| r[axis]));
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
                    t.rows().iter().map(|r| (r[0], r[axis])),
                    color.stroke_width(width),
                ))?
                .label(format!("{} ({} rows)", t.path().planner, t.rows().len()))
                .legend(line_key(color.stroke_width(width)));
            let first = &t.rows()[0];
            let last = t.rows().last().expect("rows");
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
        &title,
        ("start", "target")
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
        "![The Panda's map and diffusion plan (PCA)](./{rel}/panda-map.png)\n\n\
         *The Panda's map and diffusion plan (PCA)* ([SVG]({rel}/panda-map.svg))\n\n\
         ![The Panda's tip paths](./{rel}/panda-tip-paths.png)\n\n\
         *The Panda's tool centre point along each plan* ([SVG]({rel}/panda-tip-paths.svg))"
    ))
}
