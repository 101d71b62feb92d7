//! The scenario loader never panics, whatever the file holds: random mutations (a number
//! replaced by NaN, ±inf, 0, −1, 1e300, a string or an array; a line deleted or duplicated; a
//! byte flipped) of the bundled scenarios give a scenario or diagnostics that render, never a
//! panic; a scenario still accepted also runs on the kinematic plant without one (its time
//! limit cut to 5 s to keep the test short). Failing cases are kept in
//! `proptest-regressions/`.

use chauffeur_harness::{parse_scenario, run, RunOptions};
use chauffeur_test_support::mutate::{apply_all, mutation, no_panic};
use proptest::prelude::*;
use std::path::Path;

const BUNDLED: &[&str] = &["start_off", "lane_change", "parking", "emergency_stop"];

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn the_scenario_loader_never_panics(
        which in 0..BUNDLED.len(),
        mutations in proptest::collection::vec(mutation(), 1..4),
    ) {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../scenarios/runs")
            .join(format!("{}.toml", BUNDLED[which]));
        let original = std::fs::read_to_string(&path).unwrap();
        let text = apply_all(&original, &mutations);
        let loaded = no_panic("parse_scenario", || parse_scenario(&path, &text))?;
        match loaded {
            Err(errors) => {
                no_panic("rendering", || {
                    errors.iter().map(|(f, d)| d.render(f)).collect::<Vec<_>>()
                })?;
            }
            Ok(mut scenario) => {
                scenario.stop_after_s = scenario.stop_after_s.min(5.0);
                let options = RunOptions { wall_time: false, ..RunOptions::default() };
                no_panic("running", || {
                    let mut out = Vec::new();
                    let _ = run(&scenario, &options, &mut out, &mut |_| {});
                })?;
            }
        }
    }
}
