//! One test per rejected parameter value.

use stragen_groups::{GroupId, Layout};
use stragen_map::{MapParams, ParamError};

fn layout() -> Layout {
    Layout::from_json(
        r#"{"groups": [
          {"name": "p", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": "m"}]}]},
          {"name": "q", "subgroups": [{"name": "b", "columns": [{"name": "y", "unit": "m"}]}]}]}"#,
    )
    .unwrap()
}

fn rejected(params: MapParams) -> ParamError {
    params.check(&layout()).unwrap_err()
}

#[test]
fn defaults_are_the_papers() {
    let p = MapParams::default().check(&layout()).unwrap();
    let g = p.given();
    assert_eq!((g.zeta, g.eta), (GroupId(0), GroupId(0)));
    assert_eq!(
        (g.p, g.epsilon_b, g.alpha_f, g.q, g.noise, g.iterations),
        (0.01, 0.2, 0.1, 10, 0.001, 3000)
    );
    // Resolved for the data: t_max = 3·L, σ_f = 2·t_max/L.
    let s = p.fit(1000).unwrap();
    assert_eq!(s.t_max(), 3000);
    assert_eq!(s.sigma_f(), 6.0);
    let s = p.fit(400).unwrap();
    assert_eq!((s.t_max(), s.sigma_f()), (1200, 6.0));
}

#[test]
fn explicit_t_max_and_sigma_f_are_kept_at_fit() {
    let p = MapParams::default()
        .with_t_max(Some(50))
        .with_sigma_f(Some(2.5))
        .check(&layout())
        .unwrap();
    let s = p.fit(1000).unwrap();
    assert_eq!((s.t_max(), s.sigma_f()), (50, 2.5));
}

#[test]
fn p_zero() {
    assert_eq!(
        rejected(MapParams::default().with_p(0.0)),
        ParamError::ActivityPercentage(0.0)
    );
}

#[test]
fn p_one() {
    assert_eq!(
        rejected(MapParams::default().with_p(1.0)),
        ParamError::ActivityPercentage(1.0)
    );
}

#[test]
fn p_nan() {
    assert!(matches!(
        rejected(MapParams::default().with_p(f64::NAN)),
        ParamError::ActivityPercentage(_)
    ));
}

#[test]
fn learning_rate_out_of_range() {
    assert_eq!(
        rejected(MapParams::default().with_epsilon_b(1.5)),
        ParamError::LearningRate(1.5)
    );
    assert_eq!(
        rejected(MapParams::default().with_epsilon_b(0.0)),
        ParamError::LearningRate(0.0)
    );
}

#[test]
fn final_rate_factor_out_of_range() {
    assert_eq!(
        rejected(MapParams::default().with_alpha_f(0.0)),
        ParamError::FinalRateFactor(0.0)
    );
    assert_eq!(
        rejected(MapParams::default().with_alpha_f(1.1)),
        ParamError::FinalRateFactor(1.1)
    );
}

#[test]
fn sigma_f_not_positive() {
    assert_eq!(
        rejected(MapParams::default().with_sigma_f(Some(0.0))),
        ParamError::SigmaF(0.0)
    );
    assert!(matches!(
        rejected(MapParams::default().with_sigma_f(Some(f64::INFINITY))),
        ParamError::SigmaF(_)
    ));
}

#[test]
fn no_candidates() {
    assert_eq!(
        rejected(MapParams::default().with_q(0)),
        ParamError::Candidates(0)
    );
}

#[test]
fn no_training_iterations() {
    assert_eq!(
        rejected(MapParams::default().with_t_max(Some(0))),
        ParamError::TrainingIterations(0)
    );
}

#[test]
fn negative_or_nan_noise() {
    assert_eq!(
        rejected(MapParams::default().with_noise(-0.1)),
        ParamError::Noise(-0.1)
    );
    assert!(matches!(
        rejected(MapParams::default().with_noise(f64::NAN)),
        ParamError::Noise(_)
    ));
}

#[test]
fn no_prune_iterations() {
    assert_eq!(
        rejected(MapParams::default().with_iterations(0)),
        ParamError::PruneIterations(0)
    );
}

#[test]
fn unknown_activity_group() {
    let err = rejected(MapParams::default().with_zeta(GroupId(2)));
    assert!(matches!(
        err,
        ParamError::UnknownGroup {
            id: GroupId(2),
            groups: 2,
            ..
        }
    ));
    assert!(err.to_string().contains("ζ"));
}

#[test]
fn unknown_neighbourhood_group() {
    let err = rejected(MapParams::default().with_eta(GroupId(7)));
    assert!(err.to_string().contains("η"), "{err}");
}

#[test]
fn too_few_samples() {
    assert_eq!(
        MapParams::default()
            .check(&layout())
            .unwrap()
            .fit(1)
            .unwrap_err(),
        ParamError::TooFewSamples(1)
    );
}

#[test]
fn noise_beyond_the_data_s_span() {
    assert_eq!(
        rejected(MapParams::default().with_noise(1.5)),
        ParamError::Noise(1.5)
    );
    assert_eq!(
        rejected(MapParams::default().with_noise(1e300)),
        ParamError::Noise(1e300)
    );
    assert!(
        MapParams::default()
            .with_noise(1.0)
            .check(&layout())
            .is_ok()
    );
}
