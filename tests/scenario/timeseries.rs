//! `timeseries.csv` of a run: every number parses back to the very `f64` of the sample, each in
//! its shortest form, and the time column is the tick index times the period, with no more
//! decimals than the period has.

use quadbal::report::timeseries::{coordinate_names, to_csv};
use quadbal::report::Sample;
use quadbal::scenario::{run, PlantKind, Scenario};

/// The run's CSV split into the header and the rows' fields.
fn table(samples: &[Sample]) -> (Vec<String>, Vec<Vec<String>>) {
    let csv = to_csv(samples);
    let mut lines = csv.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_owned)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect();
    (header, rows)
}

/// The value written in `field`: NaN for an empty field.
fn parse(field: &str) -> f64 {
    if field.is_empty() {
        f64::NAN
    } else {
        field
            .parse()
            .unwrap_or_else(|e| panic!("`{field}` is not a number: {e}"))
    }
}

fn same(written: &str, value: f64, what: &str) {
    let back = parse(written);
    assert!(
        back.to_bits() == value.to_bits() || (back.is_nan() && value.is_nan()),
        "{what}: {value:?} written as `{written}`"
    );
}

fn walking_run() -> Vec<Sample> {
    let mut s = Scenario::resolve("walking-push").unwrap();
    s.plant = PlantKind::Compliant;
    s.duration = 1.0;
    run(&s).unwrap().samples
}

#[test]
fn every_value_parses_back_to_the_sample_it_was_written_from() {
    let samples = walking_run();
    let (header, rows) = table(&samples);
    assert_eq!(rows.len(), samples.len());
    let col = |name: &str| {
        header
            .iter()
            .position(|c| c == name)
            .unwrap_or_else(|| panic!("no column {name}"))
    };
    let coords = coordinate_names();
    let legs = ["LF", "RF", "LH", "RH"];
    let mut small = 0;
    for (row, s) in rows.iter().zip(&samples) {
        assert_eq!(row.len(), header.len());
        for (i, c) in coords.iter().enumerate() {
            same(&row[col(&format!("q_{c}"))], s.q[i], c);
            same(&row[col(&format!("v_{c}"))], s.v[i], c);
            same(&row[col(&format!("qdd_des_{c}"))], s.qdd_des[i], c);
            same(&row[col(&format!("qdd_adm_{c}"))], s.qdd_adm[i], c);
            if i >= 6 {
                same(&row[col(&format!("tau_{c}"))], s.tau[i - 6], c);
            }
        }
        for (j, leg) in legs.iter().enumerate() {
            for (a, axis) in ["x", "y", "z"].iter().enumerate() {
                let at = |prefix: &str| &row[col(&format!("{prefix}_{leg}_{axis}"))];
                same(at("F"), s.force[(a, j)], leg);
                same(at("Fcmd"), s.force_cmd[(a, j)], leg);
                same(at("foot"), s.feet[(a, j)], leg);
                same(at("target"), s.swing_target[j][a], leg);
                same(at("tip_acc_des"), s.tip_acc_des[j][a], leg);
                same(at("tip_acc_adm"), s.tip_acc_adm[j][a], leg);
            }
            same(&row[col(&format!("ratio_{leg}"))], s.friction_ratio[j], leg);
            same(&row[col(&format!("slip_{leg}"))], s.slip[j], leg);
        }
        same(&row[col("cop_x")], s.cop.x, "cop_x");
        same(&row[col("cop_y")], s.cop.y, "cop_y");
        same(&row[col("cop_margin")], s.cop_margin, "cop_margin");
        same(&row[col("cop_cmd_x")], s.cop_cmd.x, "cop_cmd_x");
        same(&row[col("qp_solve_us")], s.solve_us, "qp_solve_us");
        for field in &row[1..] {
            // The longest shortest round-trip f64, e.g. `-2.2250738585072014e-308`.
            assert!(field.len() <= 24, "`{field}` is not in its shortest form");
            if let Ok(x) = field.parse::<f64>() {
                if x != 0.0 && x.abs() < 1e-5 {
                    small += 1;
                }
            }
        }
    }
    // The run does have values that a plain decimal would spell with many zeros.
    assert!(small > 0);
}

#[test]
fn the_time_column_is_the_tick_time_with_no_more_decimals_than_the_period() {
    let samples = walking_run();
    let (header, rows) = table(&samples);
    assert_eq!(header[0], "t");
    for (k, row) in rows.iter().enumerate() {
        let t = &row[0];
        // The period, 0.001 s, has three decimals.
        let decimals = t.split_once('.').map_or(0, |(_, d)| d.len());
        assert!(decimals <= 3, "tick {k}: t = {t}");
        // The decimal k ms, exactly (the f64 nearest to it when read back).
        let exact = format!("{}.{:03}", k / 1000, k % 1000);
        assert_eq!(parse(t), parse(&exact), "tick {k}: t = {t}");
        assert!((parse(t) - samples[k].t).abs() < 1e-12, "tick {k}: t = {t}");
    }
}
