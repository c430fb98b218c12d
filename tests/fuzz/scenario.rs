//! Issue 15: scenario text mutated at random (seeded) from the shipped `scenarios/*.toml`
//! through `Scenario::from_toml_str`, `Simulation::new` and a few `step()`s: no panic, no
//! non-finite number in a sample, a clean named error or a run, in bounded time per input.
//! The reproducers are the regression corpus, run first.

use std::time::{Duration, Instant};

use proptest::test_runner::TestCaseError;
use quadbal::report::record::Sample;
use quadbal::report::Summary;
use quadbal::scenario::{file::BUILTIN, Scenario, Simulation, Stop};

/// Control ticks run per accepted input.
const STEPS: usize = 25;
/// Longest time one input may take (s), on a slow CI core.
const PER_INPUT: Duration = Duration::from_secs(10);

fn finite_sample(s: &Sample) -> Result<(), String> {
    let groups: [(&str, &[f64]); 10] = [
        ("t", std::slice::from_ref(&s.t)),
        ("q", s.q.as_slice()),
        ("v", s.v.as_slice()),
        ("q_des", s.q_des.as_slice()),
        ("v_des", s.v_des.as_slice()),
        ("tau", s.tau.as_slice()),
        ("feet", s.feet.as_slice()),
        ("force", s.force.as_slice()),
        ("force_cmd", s.force_cmd.as_slice()),
        ("slip", &s.slip),
    ];
    for (name, values) in groups {
        if let Some(x) = values.iter().find(|x| !x.is_finite()) {
            return Err(format!("sample at t = {}: {name} has {x}", s.t));
        }
    }
    Ok(())
}

/// Reads, builds and steps `text`; `Ok(None)` for a clean refusal, `Ok(Some(ticks))` for a
/// run, `Err` for a finding.
fn exercise(text: &str) -> Result<Option<usize>, String> {
    let started = Instant::now();
    let scenario = match Scenario::from_toml_str(text, "fuzz.toml") {
        Ok(s) => s,
        Err(e) => {
            let m = e.to_string();
            if !crate::mutate::names_file_and_place(&m, "fuzz.toml") {
                return Err(format!("error does not name the file and field: {m}"));
            }
            return Ok(None);
        }
    };
    let mut sim = match Simulation::new(&scenario) {
        Ok(sim) => sim,
        Err(e) => {
            let m = e.to_string();
            if m.is_empty() {
                return Err("empty error".into());
            }
            return Ok(None);
        }
    };
    let mut samples = Vec::new();
    for _ in 0..STEPS {
        match sim.step() {
            Ok(s) => {
                finite_sample(&s)?;
                samples.push(s);
            }
            Err(Stop::Finished) => break,
            // A controller or plant failure is a clean, named stop (the run's facts say it).
            Err(stop) => {
                if stop.to_string().is_empty() {
                    return Err("empty stop".into());
                }
                break;
            }
        }
    }
    let summary = Summary::new(sim.info(), &samples);
    let numbers = [
        summary.duration_s,
        summary.max_position_error_m,
        summary.max_angle_error_rad,
        summary.final_position_error_m,
        summary.final_angle_error_rad,
        summary.max_foot_slip_m,
    ];
    if numbers.iter().any(|x| !x.is_finite()) {
        return Err(format!("non-finite summary: {}", summary.verdict()));
    }
    if started.elapsed() > PER_INPUT {
        return Err(format!("took {:?}", started.elapsed()));
    }
    Ok(Some(samples.len()))
}

/// The scenario reproducers: each one change to a shipped file.
fn corpus() -> Vec<(&'static str, String)> {
    let standing = BUILTIN[0].1;
    let compliant = crate::mutate::set(standing, "plant", "\"compliant\"");
    vec![
        (
            "duration = 1e300",
            crate::mutate::set(standing, "duration", "1e300"),
        ),
        (
            "duration = 1e7",
            crate::mutate::set(standing, "duration", "1e7"),
        ),
        (
            "duration = 1000",
            crate::mutate::set(standing, "duration", "1000"),
        ),
        (
            "rigid_substep = 1e-9",
            crate::mutate::set(standing, "rigid_substep", "1e-9"),
        ),
        (
            "push.force_per_weight = 1e300, compliant",
            crate::mutate::set(&compliant, "force_per_weight", "[1e300, 0, 0]"),
        ),
        (
            "compliant_substep = 1e-9, compliant",
            crate::mutate::set(&compliant, "compliant_substep", "1e-9"),
        ),
    ]
}

#[test]
fn the_reproducers_are_refused_cleanly() {
    for (name, text) in corpus() {
        let started = Instant::now();
        assert_eq!(exercise(&text), Ok(None), "{name}");
        assert!(started.elapsed() < Duration::from_secs(1), "{name}");
    }
}

#[test]
fn mutated_scenarios_run_or_are_refused_cleanly() {
    let cases = crate::mutate::cases(3000);
    let mut runner = crate::mutate::runner(cases, 1);
    let started = Instant::now();
    let counts = std::cell::RefCell::new((0usize, 0usize));
    let strategy = (0..BUILTIN.len(), crate::mutate::mutations());
    let result = runner.run(&strategy, |(file, ms)| {
        let text = crate::mutate::apply_all(BUILTIN[file].1, &ms);
        match exercise(&text) {
            Ok(None) => counts.borrow_mut().0 += 1,
            Ok(Some(_)) => counts.borrow_mut().1 += 1,
            Err(finding) => return Err(TestCaseError::fail(format!("{finding}\n---\n{text}"))),
        }
        Ok(())
    });
    let (refused, ran) = *counts.borrow();
    eprintln!(
        "scenario fuzz: {cases} cases ({refused} refused, {ran} ran) in {:.1} s",
        started.elapsed().as_secs_f64()
    );
    if let Err(e) = result {
        panic!("{e}");
    }
}
