//! The first pass over a URDF's text, before urdf-rs builds anything: one streaming read
//! (quick-xml, no tree) that bounds what the rest may cost and keeps only what a URDF
//! means.
//!
//! * **Bounds.** Nesting at most [`MAX_XML_DEPTH`] deep (the XML parser urdf-rs uses
//!   recurses: 30 000 nested elements overflowed the stack); at most [`MAX_LINKS`]
//!   links, [`MAX_JOINTS`] joints and [`MAX_KEPT_ELEMENTS`] URDF elements; no attribute
//!   longer than [`MAX_ATTRIBUTE_BYTES`]. So the parse after it takes memory in
//!   proportion to what is kept, whatever else the file holds.
//! * **What is kept.** The elements of the URDF specification at their places
//!   (`robot` › `link`, `joint`, `material`; a link's `inertial`, `visual`, `collision`
//!   and theirs; a joint's `parent`, `child`, `origin`, `axis`, `limit`, `calibration`,
//!   `dynamics`, `mimic`, `safety_controller`). Foreign elements (`gazebo`,
//!   `transmission`, `ros2_control`, xacro leftovers, anything unknown) are skipped with
//!   all they hold, as spec §12 says; so are `<texture>` elements, which the model
//!   does not use (real robots ship them without `filename`). Text, comments and
//!   processing instructions carry nothing a URDF reads.
//! * **Lines.** Every refusal names its line; the line of each link and joint is kept
//!   for the later checks, in document order.

use crate::error::Problem;
use quick_xml::events::{BytesStart, Event};
use std::fmt::Write as _;

/// Deepest element nesting read (a URDF's deepest is 5: `robot` › `link` › `visual` ›
/// `geometry` › `mesh`; foreign blocks such as `<gazebo>` plugins go a few deeper).
pub const MAX_XML_DEPTH: usize = 256;
/// Most links a URDF may have (a humanoid has about 100; a layout of this many leaf
/// links' positions is still within the layout limit).
pub const MAX_LINKS: usize = 10_000;
/// Most joints a URDF may have.
pub const MAX_JOINTS: usize = 10_000;
/// Most URDF elements kept (links, joints and all they hold; the largest robot of
/// `example-robot-data`, a TIAGo with two arms, has about 3 900).
pub const MAX_KEPT_ELEMENTS: usize = 50_000;
/// Longest attribute value, bytes (names, mesh file names, number lists).
pub const MAX_ATTRIBUTE_BYTES: usize = 4096;

/// What the first pass found: the text urdf-rs reads, and where things were.
pub(crate) struct Prescan {
    /// The kept elements, re-written (attributes escaped again).
    pub(crate) text: String,
    /// The line of each `<link>`, in document order.
    pub(crate) link_lines: Vec<usize>,
    /// The line of each `<joint>`, in document order.
    pub(crate) joint_lines: Vec<usize>,
    /// Whether each joint has a `<limit>`, in document order.
    pub(crate) joint_has_limit: Vec<bool>,
    /// The lines of each link's `<collision>` elements, links in document order.
    pub(crate) collision_lines: Vec<Vec<usize>>,
}

/// Where an element may be: its parent's name → the children kept.
fn kept(parent: &str, child: &str) -> bool {
    matches!(
        (parent, child),
        ("", "robot")
            | ("robot", "link" | "joint" | "material")
            | ("link", "inertial" | "visual" | "collision")
            | ("inertial", "origin" | "mass" | "inertia")
            | ("visual", "origin" | "geometry" | "material")
            | ("collision", "origin" | "geometry")
            | (
                "geometry",
                "box" | "cylinder" | "capsule" | "sphere" | "mesh"
            )
            | ("material", "color")
            | (
                "joint",
                "parent"
                    | "child"
                    | "origin"
                    | "axis"
                    | "limit"
                    | "calibration"
                    | "dynamics"
                    | "mimic"
                    | "safety_controller"
            )
    )
}

/// Attributes an element must have (urdf-rs refuses it otherwise, without a line).
fn required(parent: &str, element: &str, version_1_2: bool) -> &'static [&'static str] {
    match (parent, element) {
        ("robot", "link" | "material") => &["name"],
        ("robot", "joint") => &["name", "type"],
        ("joint", "parent" | "child") => &["link"],
        ("joint", "mimic") => &["joint"],
        ("joint", "limit") if !version_1_2 => &["effort", "velocity"],
        ("joint", "safety_controller") => &["k_velocity"],
        ("inertial", "mass") => &["value"],
        ("inertial", "inertia") => &["ixx", "ixy", "ixz", "iyy", "iyz", "izz"],
        ("geometry", "box") => &["size"],
        ("geometry", "cylinder" | "capsule") => &["radius", "length"],
        ("geometry", "sphere") => &["radius"],
        ("geometry", "mesh") => &["filename"],
        ("material", "color") => &["rgba"],
        _ => &[],
    }
}

/// How many numbers an attribute holds, where it holds numbers.
fn numbers(element: &str, attribute: &str) -> Option<usize> {
    Some(match (element, attribute) {
        ("origin", "xyz" | "rpy") | ("axis", "xyz") | ("box", "size") | ("mesh", "scale") => 3,
        ("origin", "quat_xyzw") | ("color", "rgba") => 4,
        ("mass", "value")
        | ("inertia", "ixx" | "ixy" | "ixz" | "iyy" | "iyz" | "izz")
        | ("cylinder" | "capsule", "radius" | "length")
        | ("sphere", "radius")
        | (
            "limit",
            "lower" | "upper" | "effort" | "velocity" | "acceleration" | "deceleration" | "jerk",
        )
        | ("dynamics", "damping" | "friction")
        | ("mimic", "multiplier" | "offset")
        | ("calibration", "rising" | "falling")
        | (
            "safety_controller",
            "soft_lower_limit" | "soft_upper_limit" | "k_position" | "k_velocity",
        ) => 1,
        _ => return None,
    })
}

/// Counts lines as the reader moves forward (each byte looked at once).
struct Lines<'t> {
    text: &'t [u8],
    at: usize,
    line: usize,
}

impl Lines<'_> {
    /// The 1-based line of byte `offset` (never before the last one asked).
    fn at(&mut self, offset: u64) -> usize {
        let offset = (offset as usize).min(self.text.len());
        if offset > self.at {
            self.line += memchr_count(&self.text[self.at..offset]);
            self.at = offset;
        }
        self.line
    }
}

fn memchr_count(bytes: &[u8]) -> usize {
    bytes.iter().filter(|&&b| b == b'\n').count()
}

/// The first pass over `text` (see the module's note).
pub(crate) fn prescan(text: &str) -> Result<Prescan, Problem> {
    let mut reader = quick_xml::Reader::from_str(text);
    reader.config_mut().check_end_names = true;
    let mut lines = Lines {
        text: text.as_bytes(),
        at: 0,
        line: 1,
    };
    let mut out = Prescan {
        text: String::with_capacity(text.len().min(1 << 20)),
        link_lines: Vec::new(),
        joint_lines: Vec::new(),
        joint_has_limit: Vec::new(),
        collision_lines: Vec::new(),
    };
    // The open elements (a skipped one's children are skipped too).
    let mut open: Vec<Open> = Vec::new();
    // The `<visual>` being read, if any.
    let mut visual: Option<Visual> = None;
    let mut kept_count = 0usize;
    let mut version_1_2 = false;
    let mut roots = 0usize;
    loop {
        let start = reader.buffer_position();
        let event = reader.read_event().map_err(|e| {
            let line = lines.at(reader.error_position());
            xml_problem(line, &e.to_string())
        })?;
        let line = lines.at(start);
        match event {
            Event::Start(ref e) | Event::Empty(ref e) => {
                let empty = matches!(event, Event::Empty(_));
                if open.len() >= MAX_XML_DEPTH {
                    return Err(xml_problem(
                        line,
                        &format!("elements nested deeper than {MAX_XML_DEPTH}"),
                    ));
                }
                let name = std::str::from_utf8(e.name().as_ref())
                    .map_err(|_| xml_problem(line, "an element name is not UTF-8"))?
                    .to_owned();
                if open.is_empty() {
                    roots += 1;
                    if roots > 1 {
                        return Err(xml_problem(
                            line,
                            &format!("a second root element <{name}> (an XML document has one)"),
                        ));
                    }
                    if name != "robot" {
                        return Err(xml_problem(
                            line,
                            &format!("the root element is <{name}>, not <robot>"),
                        ));
                    }
                }
                let (parent, parent_kept) = open
                    .last()
                    .map_or(("", true), |o| (o.name.as_str(), o.kept));
                let mut keep = parent_kept && kept(parent, &name);
                if let (false, true, Some(o)) = (keep, parent_kept, open.last_mut()) {
                    o.skipped.get_or_insert_with(|| name.clone());
                }
                if keep && let Some(o) = open.last_mut() {
                    // Each child of a joint, an inertial, a visual, a collision, a
                    // material or a geometry is there once; a link has one inertial.
                    let twice = match o.name.as_str() {
                        "robot" => false,
                        "link" => name == "inertial" && o.children.contains(&name),
                        "geometry" => !o.children.is_empty(),
                        _ => o.children.contains(&name),
                    };
                    if twice {
                        return Err(xml_problem(
                            line,
                            &format!(
                                "<{}> at line {} has a second <{name}> (it takes one)",
                                o.name, o.line
                            ),
                        ));
                    }
                    o.children.push(name.clone());
                }
                let parent = open.last().map_or("", |o| o.name.as_str());
                if keep {
                    kept_count += 1;
                    if kept_count > MAX_KEPT_ELEMENTS {
                        return Err(Problem::TooMany {
                            what: "URDF elements",
                            limit: MAX_KEPT_ELEMENTS,
                            line,
                        });
                    }
                    if name == "robot" {
                        version_1_2 = attribute(e, "version", line)?.is_some_and(|v| {
                            v.trim()
                                .split_once('.')
                                .and_then(|(a, b)| {
                                    Some((a.parse::<u32>().ok()?, b.parse::<u32>().ok()?))
                                })
                                .is_some_and(|v| v >= (1, 2))
                        });
                    }
                    let over = |what, count, limit| {
                        if count > limit {
                            Err(Problem::TooMany { what, limit, line })
                        } else {
                            Ok(())
                        }
                    };
                    match (parent, name.as_str()) {
                        ("robot", "link") => {
                            out.link_lines.push(line);
                            out.collision_lines.push(Vec::new());
                            over("links", out.link_lines.len(), MAX_LINKS)?;
                        }
                        ("robot", "joint") => {
                            out.joint_lines.push(line);
                            out.joint_has_limit.push(false);
                            over("joints", out.joint_lines.len(), MAX_JOINTS)?;
                        }
                        ("link", "collision") => {
                            if let Some(lines) = out.collision_lines.last_mut() {
                                lines.push(line);
                            }
                        }
                        ("joint", "limit") => {
                            if let Some(has) = out.joint_has_limit.last_mut() {
                                *has = true;
                            }
                        }
                        _ => {}
                    }
                    if (parent, name.as_str()) == ("link", "visual") {
                        visual = Some(Visual {
                            start: out.text.len(),
                            incomplete: false,
                        });
                    }
                    match write_start(&mut out.text, parent, &name, e, empty, version_1_2, line) {
                        Ok(()) => {}
                        // An incomplete visual is left out (it does not stop kinematics);
                        // what it holds is skipped.
                        Err(Problem::MissingAttribute { .. }) if visual.is_some() => {
                            if let Some(v) = visual.as_mut() {
                                v.incomplete = true;
                            }
                            keep = false;
                        }
                        Err(problem) => return Err(problem),
                    }
                } else {
                    // Skipped, but its attributes are still bounded.
                    for a in e.attributes() {
                        let a = a.map_err(|err| xml_problem(line, &err.to_string()))?;
                        if a.value.len() > MAX_ATTRIBUTE_BYTES {
                            return Err(long_attribute(&name, &a, line));
                        }
                    }
                }
                let here = Open {
                    name,
                    kept: keep,
                    line,
                    children: Vec::new(),
                    skipped: None,
                };
                if empty {
                    close(here, &mut out.text, false, &mut visual)?;
                } else {
                    open.push(here);
                }
            }
            Event::End(_) => {
                if let Some(o) = open.pop() {
                    close(o, &mut out.text, true, &mut visual)?;
                }
            }
            Event::Eof => break,
            // Text, comments, CDATA, declarations, processing instructions, the
            // document type and entity references: nothing a URDF reads.
            _ => {}
        }
    }
    if let Some(o) = open.last() {
        return Err(xml_problem(
            lines.at(text.len() as u64),
            &format!(
                "the file ends inside <{}> of line {} (it is not closed)",
                o.name, o.line
            ),
        ));
    }
    if roots == 0 {
        return Err(xml_problem(1, "no <robot> element"));
    }
    Ok(out)
}

/// A `<visual>` being read: where its text starts in the output, and whether it lacks
/// something (then it is cut out when it ends).
struct Visual {
    start: usize,
    incomplete: bool,
}

/// Ends `o` ([`Open::close`]); a `<visual>` that lacked an attribute or a shape is cut
/// from the output when it ends.
fn close(
    o: Open,
    out: &mut String,
    end_tag: bool,
    visual: &mut Option<Visual>,
) -> Result<(), Problem> {
    let is_visual = o.kept && o.name == "visual";
    match o.close(out, end_tag) {
        Ok(()) => {}
        Err(Problem::NoShape { .. }) if visual.is_some() => {
            if let Some(v) = visual.as_mut() {
                v.incomplete = true;
            }
        }
        Err(problem) => return Err(problem),
    }
    if is_visual
        && let Some(v) = visual.take()
        && v.incomplete
    {
        out.truncate(v.start);
    }
    Ok(())
}

/// An element open in the first pass.
struct Open {
    name: String,
    /// Whether it is kept (a URDF element at its place).
    kept: bool,
    /// The line it starts on.
    line: usize,
    /// Its kept children's names, so far.
    children: Vec<String>,
    /// Its first child that was skipped.
    skipped: Option<String>,
}

impl Open {
    /// Ends the element: its end tag written if it is kept; a `<geometry>` must have
    /// held a shape.
    fn close(self, out: &mut String, end_tag: bool) -> Result<(), Problem> {
        if !self.kept {
            return Ok(());
        }
        if self.name == "geometry" && self.children.is_empty() {
            return Err(Problem::NoShape {
                found: self.skipped,
                line: self.line,
            });
        }
        if end_tag {
            let _ = write!(out, "</{}>", self.name);
        }
        Ok(())
    }
}

fn xml_problem(line: usize, message: &str) -> Problem {
    Problem::XmlAt {
        message: message.to_owned(),
        line,
    }
}

fn long_attribute(
    element: &str,
    a: &quick_xml::events::attributes::Attribute<'_>,
    line: usize,
) -> Problem {
    xml_problem(
        line,
        &format!(
            "<{element} {}>: the value is {} bytes, longer than the limit of {MAX_ATTRIBUTE_BYTES}",
            String::from_utf8_lossy(a.key.as_ref()),
            a.value.len()
        ),
    )
}

/// The unescaped value of attribute `key` of `e`, if it has one.
fn attribute(e: &BytesStart<'_>, key: &str, line: usize) -> Result<Option<String>, Problem> {
    for a in e.attributes() {
        let a = a.map_err(|err| xml_problem(line, &err.to_string()))?;
        if a.key.as_ref() == key.as_bytes() {
            let value = a
                .unescape_value()
                .map_err(|err| xml_problem(line, &format!("<… {key}>: {err}")))?;
            return Ok(Some(value.into_owned()));
        }
    }
    Ok(None)
}

/// Writes a kept element's start tag, checking its attributes.
fn write_start(
    out: &mut String,
    parent: &str,
    name: &str,
    e: &BytesStart<'_>,
    empty: bool,
    version_1_2: bool,
    line: usize,
) -> Result<(), Problem> {
    let mut present: Vec<String> = Vec::new();
    let mut tag = String::with_capacity(e.len() + 2);
    tag.push('<');
    tag.push_str(name);
    for a in e.attributes() {
        let a = a.map_err(|err| xml_problem(line, &format!("<{name}>: {err}")))?;
        if a.value.len() > MAX_ATTRIBUTE_BYTES {
            return Err(long_attribute(name, &a, line));
        }
        let key = std::str::from_utf8(a.key.as_ref())
            .map_err(|_| xml_problem(line, &format!("<{name}>: an attribute name is not UTF-8")))?;
        let value = a
            .unescape_value()
            .map_err(|err| xml_problem(line, &format!("<{name} {key}>: {err}")))?;
        if let Some(n) = numbers(name, key) {
            let parsed: Vec<&str> = value.split_whitespace().collect();
            let bad = parsed.iter().find(|w| w.parse::<f64>().is_err());
            if parsed.len() != n || bad.is_some() {
                return Err(Problem::BadNumbers {
                    element: name.to_owned(),
                    attribute: key.to_owned(),
                    value: value.chars().take(80).collect(),
                    expected: n,
                    line,
                });
            }
        }
        let _ = write!(
            tag,
            " {key}=\"{}\"",
            quick_xml::escape::escape(value.as_ref())
        );
        present.push(key.to_owned());
    }
    for &needed in required(parent, name, version_1_2) {
        if !present.iter().any(|p| p == needed) {
            return Err(Problem::MissingAttribute {
                element: name.to_owned(),
                attribute: needed,
                line,
            });
        }
    }
    tag.push_str(if empty { "/>" } else { ">" });
    out.push_str(&tag);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn foreign_elements_and_textures_are_dropped_and_lines_kept() {
        let text = "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n  <gazebo><plugin><a><b/></a></plugin></gazebo>\n  <link name=\"a\">\n    <visual><geometry><box size=\"1 1 1\"/></geometry>\n      <material name=\"m\"><texture/></material></visual>\n  </link>\n  <!-- <link name=\"x\"/> -->\n  <link name=\"b\"/>\n  <joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\n</robot>\n";
        let p = prescan(text).unwrap();
        assert_eq!(p.link_lines, [4, 9]);
        assert_eq!(p.joint_lines, [10]);
        assert_eq!(p.joint_has_limit, [false]);
        assert!(!p.text.contains("gazebo") && !p.text.contains("texture"));
        assert!(p.text.contains("<box size=\"1 1 1\"/>"));
    }

    #[test]
    fn depth_and_closing_are_checked_with_lines() {
        let deep = format!(
            "<robot name=\"r\">\n{}{}</robot>",
            "<a>".repeat(30_000),
            "</a>".repeat(30_000)
        );
        let e = prescan(&deep).err().unwrap().to_string();
        assert!(e.contains("line 2") && e.contains("deeper than 256"), "{e}");
        let open = "<robot name=\"r\">\n<link name=\"a\">\n";
        let e = prescan(open).err().unwrap().to_string();
        assert!(e.contains("not closed"), "{e}");
    }
}
