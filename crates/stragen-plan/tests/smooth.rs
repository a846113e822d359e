//! `smooth_polyline` against a known set decided exactly in closed form: the L-shaped
//! region {x ≤ 1 or y ≤ 1}, where a segment is known iff the parameters where it has
//! x > 1 and those where it has y > 1 (two intervals) do not meet. What the function
//! documents, over random polylines and both modes: the ends stay, every given segment
//! that is not known stays with its ends, every new segment is known, the length never
//! grows, the points stay within their bound (never more in `Corners`); and the result is
//! deterministic.

use proptest::prelude::*;
use stragen_plan::{SmoothMode, Smoothed, smooth_polyline};

type P = [f64; 2];

/// The parameters in [0, 1] where `a + t (b − a)` has coordinate `c` above 1: an
/// interval (lo, hi), or none.
fn above(a: &P, b: &P, c: usize) -> Option<(f64, f64)> {
    let (x0, d) = (a[c], b[c] - a[c]);
    if d == 0.0 {
        return (x0 > 1.0).then_some((0.0, 1.0));
    }
    let t = (1.0 - x0) / d;
    let (lo, hi) = if d > 0.0 { (t, 1.0) } else { (0.0, t) };
    let (lo, hi) = (lo.max(0.0), hi.min(1.0));
    (lo < hi || (lo == hi && d == 0.0)).then_some((lo, hi))
}

fn known(a: &P, b: &P) -> bool {
    match (above(a, b, 0), above(a, b, 1)) {
        (Some((l0, h0)), Some((l1, h1))) => l0.max(l1) >= h0.min(h1),
        _ => true,
    }
}

fn lerp(a: &P, b: &P, s: f64) -> P {
    [a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])]
}

fn length(a: &P, b: &P) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

fn total(points: &[P]) -> f64 {
    points.windows(2).map(|w| length(&w[0], &w[1])).sum()
}

fn smooth(points: &[P], mode: SmoothMode) -> Smoothed<P> {
    smooth_polyline(points, mode, lerp, length, |a: &P, b: &P| {
        Ok::<_, ()>(known(a, b))
    })
    .unwrap()
}

/// A point of the L: x in [0, 1] and y in [0, 3], or the other way round.
fn point() -> impl Strategy<Value = P> {
    (0.0..1.0f64, 0.0..3.0f64, any::<bool>())
        .prop_map(|(u, v, flip)| if flip { [v, u] } else { [u, v] })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn smoothing_keeps_its_promises(points in prop::collection::vec(point(), 2..12), corners in any::<bool>()) {
        let mode = if corners { SmoothMode::Corners } else { SmoothMode::Length };
        let s = smooth(&points, mode);
        prop_assert_eq!(s.points.len(), s.origin.len());
        prop_assert_eq!(s.points[0], points[0]);
        prop_assert_eq!(*s.points.last().unwrap(), *points.last().unwrap());
        prop_assert_eq!(s.origin[0], Some(0));
        prop_assert_eq!(*s.origin.last().unwrap(), Some(points.len() - 1));
        prop_assert!(s.points.len() <= 4 * points.len() + 64);
        if mode == SmoothMode::Corners {
            prop_assert!(s.points.len() <= points.len());
        }
        for (p, o) in s.points.iter().zip(&s.origin) {
            if let Some(i) = o {
                prop_assert_eq!(*p, points[*i]);
            }
        }
        // Every given segment that is not known is still there; every other is known.
        for (i, w) in points.windows(2).enumerate() {
            if !known(&w[0], &w[1]) {
                prop_assert!(
                    (0..s.points.len() - 1).any(|j| s.kept_segment(j) == Some(i)),
                    "given segment {} is not known and was not kept", i
                );
            }
        }
        for j in 0..s.points.len() - 1 {
            if s.kept_segment(j).is_none() {
                prop_assert!(known(&s.points[j], &s.points[j + 1]), "new segment {} is not known", j);
            }
        }
        prop_assert!((s.before - total(&points)).abs() <= 1e-12 * s.before.max(1.0));
        prop_assert!((s.after - total(&s.points)).abs() <= 1e-12 * s.before.max(1.0));
        prop_assert!(s.after <= s.before + 1e-12 * s.before.max(1.0));
        prop_assert_eq!(smooth(&points, mode), s);
    }
}

#[test]
fn an_l_is_tightened_towards_its_corner_and_no_further() {
    // From the end of one arm to the end of the other, by the far corner (0, 0): the
    // shortest path through the L bends at (1, 1), length 2 · √(1 + 4) ≈ 4.472.
    let points = [[0.5, 3.0], [0.0, 0.0], [3.0, 0.5]];
    let shortest = 2.0 * (0.5f64.powi(2) + 2.0f64.powi(2)).sqrt();
    for mode in [SmoothMode::Length, SmoothMode::Corners] {
        let s = smooth(&points, mode);
        assert!(s.before > 6.0);
        assert!(
            s.after >= shortest - 1e-9,
            "{mode:?}: {} below the shortest",
            s.after
        );
        assert!(
            s.after <= 1.02 * shortest,
            "{mode:?}: {} against the shortest {shortest}",
            s.after
        );
    }
    // With one corner to move, sliding alone reaches the bend at (1, 1).
    assert_eq!(smooth(&points, SmoothMode::Corners).points.len(), 3);
    // A corner whose sides are not both known stays: the same polyline with its second
    // side leaving the L.
    let out = [[0.5, 3.0], [0.0, 0.0], [3.0, 3.0]];
    let s = smooth(&out, SmoothMode::Length);
    assert_eq!(s.points, out);
    assert_eq!(s.origin, [Some(0), Some(1), Some(2)]);
}

#[test]
fn the_known_test_s_error_is_returned() {
    let points = [[0.5, 3.0], [0.0, 0.0], [3.0, 0.5]];
    let mut calls = 0;
    let e = smooth_polyline(&points, SmoothMode::Length, lerp, length, |_: &P, _: &P| {
        calls += 1;
        if calls == 3 { Err("refused") } else { Ok(true) }
    });
    assert_eq!(e, Err("refused"));
}
